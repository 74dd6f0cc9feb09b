"""``TrainConfig``: one training run's settings, checked before anything is built.

Defaults are the paper's (Secs. 2.3, 3) where it gives a value; every other field says why it
has its value. ``TrainConfig.from_dict`` reads ``--config`` JSON with each field type-checked
(:mod:`glider_rl.common.fields`); :meth:`TrainConfig.validate` checks values and ranges.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field
from typing import Any

from glider_rl.common.fields import check_field_types
from glider_rl.envs.observations import OBSERVATIONS, feature_names
from glider_rl.rl.buffer import ReplayBuffer
from glider_rl.rl.ddpg import DDPGConfig, config_from_dict
from glider_rl.sim.envelope import Envelope
from glider_rl.sim.launch import get_launch
from glider_rl.sim.uncertainty import get_level

EXPLORATIONS = ("random", "lqr")
TASKS = ("glide", "target")
# LQR variants that demonstrate; "lqr-optimal" tracks the range limit of the nominal launch in calm air (one plan
# per launch, solved once and cached), whatever the episode's dispersion and wind; "lqr-optimal-oracle" is planned
# again each episode on its truth: launch, steady wind and drawn aircraft (controllers.lqr.oracle_tracker)
DEMONSTRATORS = ("lqr", "lqr-integral", "lqr-glide", "lqr-optimal", "lqr-optimal-oracle")
# the target task's demonstrators: its guidance laws over lqr-glide (controllers.guidance)
TARGET_DEMONSTRATORS = ("mpc", "energy")
# what the network's two outputs command: the fins, or lqr-glide's heading and alpha (controllers.commanded)
ACTIONS = ("fins", "commands")


@dataclass(frozen=True)
class TrainConfig:
    """One training run. Budget: ``episodes`` or ``steps`` (env steps), whichever is given."""

    # "glide": Sec. 3's maximum-range glide; "target": glide to an aim point drawn per episode in the footprint
    # (envs.target, whose reward replaces `reward`)
    task: str = "glide"
    footprint_bearings: int = 36  # the target task: the footprint's bearings (glider-compare's --footprint-bearings)
    footprint_nodes: int = 80  # the target task: its collocation intervals per bearing (--footprint-nodes)
    # "fins": the network commands the fins (eq. 2's actions); "commands" (the target task): a heading off the aim
    # point's bearing and an alpha offset that lqr-glide flies (controllers.commanded), labelled with the guidance
    # law's own commands
    action: str = "fins"
    launch: str = "LC1"
    launches: tuple[str, ...] = ()  # option: several launches, episode i (training and evaluation) from launches[i % n]
    condition: str = "calm"
    reward: str = "paper"  # eqs. (7)-(8)
    observation: str = "state"  # eq. (2); "extended": alpha, beta, Mach, course error and energy height join it;
    # "navigation": the cross-range integral too (so the lqr-integral family's labels are a function of the input), and
    # the network also reads the altitude clipped at observations.LOW_ALTITUDE_FT (the float below 500 ft)
    episodes: int | None = None
    steps: int | None = None
    seed: int = 0
    exploration_steps: int = 10_000  # Sec. 3: random actions before learning; paper gives no count
    exploration: str = "random"  # Sec. 3: "random"; option "lqr": the LQR's glides (plus demo_noise) as demonstrations
    demo_noise: float = 0.02  # Gaussian noise on the LQR's fin commands (env units) during "lqr" exploration
    # "lqr" exploration: which LQR variant demonstrates (DEMONSTRATORS); the target task's: a guidance law
    # (TARGET_DEMONSTRATORS)
    demonstrator: str = "lqr"
    demo_alpha_deg: tuple[float, ...] = ()  # "lqr" exploration: one LQR per alpha, in turn (empty: launch trim)
    # demonstrator "lqr-optimal": the floor of its reference altitude (LQRConfig.flare_clearance_ft), so the float
    # that ends the optimal glide is demonstrated at a height a cloned policy can hold without touching the ground
    demo_flare_clearance_ft: float = 5.0
    # the demonstrator LQR's Bryson fin limit (LQRConfig.limits.fin_norm, R = 1/fin^2): a smaller one is a gentler
    # tracker, which stays inside the envelope with a slower fin (uncertainty "moderate" doubles its lag)
    demo_fin_norm: float = 0.25
    # the demonstrator LQR's alpha limiter (LQRConfig.alpha_limit_deg; None: off): above it, its fins and so its
    # labels push the nose down. Past the float's Mach floor the labels at a student's slower states pulled toward the
    # stall (-0.45 to -0.53 in actor units at alpha 13-17 deg, below 1,000 ft), and the student fitted them
    demo_alpha_limit_deg: float | None = None
    pretrain_steps: int = 0  # option: behaviour-cloning steps of the actor, then as many critic-only steps
    pretrain_batch_size: int | None = None  # the cloning steps' minibatch (None: agent.batch_size)
    pretrain_lr: float | None = None  # the cloning steps' learning rate, cosine-annealed to 0 (None: agent.actor_lr)
    # option: after exploration too, the demonstrator labels every state the agent visits with its own action, and the
    # cloning term (agent.bc_weight) regresses those labels (DAgger, Ross et al. 2011), not the agent's own actions
    demonstrator_labels: bool = False
    # option: in this share of the episodes after exploration the demonstrator flies the glide, unrecorded, down to
    # an energy height drawn uniformly from handover_energy_ft, and the agent flies the rest: the end of the glide
    # (the pull-up and float of lqr-optimal) is then flown, and labelled, many times per full glide's steps
    handover_share: float = 0.0
    handover_energy_ft: tuple[float, float] = (5_000.0, 15_000.0)
    # option: after the step budget, rounds of classic DAgger (Ross et al. 2011): the actor flies dagger_episodes
    # glides without noise, the demonstrator labels every state, and the actor is refitted to all the labels in the
    # buffer. The learning phase labels the states of the actors it passes through; the final actor's own states are
    # labelled only by a round (its float, off those labels, ended glides near stall in the robust recipe)
    dagger_rounds: int = 0
    dagger_episodes: int = 16  # glides per round, the launches in turn
    dagger_fit_steps: int = 5_000  # cloning steps per refit, minibatch pretrain_batch_size (or agent.batch_size)
    dagger_lr: float = 1e-4  # the refit's learning rate, cosine-annealed to 0 in each round
    chunk_size: int = 1_000  # Sec. 2.3: "data ... fed to the neural nets in chunks"; size not given
    updates_per_step: float = 1.0
    calibration_share: float = 0.01  # each eq. (7) term's share of the mean reward after calibration
    # episodes between evaluations (Sec. 2.3: "the best model was saved"); 0: only the final evaluation, so best.pt
    # is the last actor (no selection, which on a few evaluation glides picks a checkpoint by their chance)
    eval_interval: int = 10
    eval_episodes: int = 1
    best_metric: str = "return"  # best.pt by evaluation "return", or "range_km": most successes, then range
    checkpoint_interval: int = 10  # episodes between last.pt writes
    max_flight_time_s: float = 1500.0
    dispersion: bool = False  # launch dispersions (env.Dispersion) in training episodes
    # option: the uncertainty level (glider_rl.sim.uncertainty.LEVELS, or one part of one: LEVEL-PART) drawn per
    # training and evaluation episode: model error, actuators and the sensors the policy reads through
    uncertainty: str = "none"
    # option: levels to train on instead, one per training episode drawn uniformly from the episode's seed (a resumed
    # run draws the same); evaluation keeps `uncertainty`. ("moderate", "severe"): a severe episode's failing fin and
    # fourfold lag are then seen in training, which "moderate" alone never shows (it has no fin failure)
    uncertainty_mix: tuple[str, ...] = ()
    # option: the demonstrator labels from the true state, the student learns from what its sensors read (privileged
    # learning, "learning by cheating"); False: the demonstrator reads the student's own observation
    privileged_labels: bool = False
    torch_threads: int = 1  # 2 make an update ~18 % faster on 2 cores but leave none for a second run
    agent: DDPGConfig = field(default_factory=DDPGConfig)

    def validate(self) -> None:
        """ValueError naming the first field whose value is out of range or not one of its choices."""
        self._check_budget()
        self._check_choices()
        self._check_ranges()
        self._check_demonstrator_design()
        self._check_options()
        self.agent.validate()
        self._check_buffer_fits()

    def _check_budget(self) -> None:
        if (self.episodes is None) == (self.steps is None):
            raise ValueError("give exactly one budget: episodes or steps")
        budget = self.episodes if self.episodes is not None else self.steps
        if budget <= 0:
            raise ValueError(f"the budget must be positive, got {budget}")

    def _check_choices(self) -> None:
        choices = [("task", TASKS), ("best_metric", ("return", "range_km")), ("exploration", EXPLORATIONS),
                   ("observation", OBSERVATIONS), ("action", ACTIONS)]
        if self.task == "glide":
            choices.append(("demonstrator", DEMONSTRATORS))
        elif self.exploration == "lqr":  # the target task has no LQR default: a demonstrator is named when one flies
            choices.append(("demonstrator", TARGET_DEMONSTRATORS))
        for name, valid in choices:
            if getattr(self, name) not in valid:
                raise ValueError(f"unknown {name} {getattr(self, name)!r}; valid: {', '.join(valid)}")
        for level in (self.uncertainty, *self.uncertainty_mix):
            get_level(level)  # a level or a level's part; UncertaintyError (a ValueError) names the choices
        headings = {get_launch(name).heading_deg for name in self.training_launches()}
        if len(headings) > 1:
            names = ", ".join(self.launches)
            raise ValueError(f"launches {names} have different headings; one policy flies one course")

    def _check_ranges(self) -> None:
        for name in ("pretrain_batch_size", "pretrain_lr"):
            if getattr(self, name) is not None and getattr(self, name) <= 0:
                raise ValueError(f"{name} must be positive (or null for the agent's own), got {getattr(self, name)}")
        if not 0.0 <= self.handover_share < 1.0:  # some whole glides: those are what is evaluated, and they progress
            raise ValueError(f"handover_share must be in [0, 1), got {self.handover_share}")
        low, high = self.handover_energy_ft
        if not 0.0 <= low <= high:
            raise ValueError(f"handover_energy_ft must be (low, high) with 0 <= low <= high, got {low}, {high}")
        for name in ("exploration_steps", "pretrain_steps", "chunk_size", "eval_interval", "eval_episodes",
                     "checkpoint_interval", "torch_threads", "dagger_rounds", "dagger_episodes", "dagger_fit_steps"):
            zero_allowed = name in ("exploration_steps", "pretrain_steps", "eval_interval", "dagger_rounds")
            if getattr(self, name) < (0 if zero_allowed else 1):
                raise ValueError(f"{name} must be {'>= 0' if zero_allowed else 'positive'}, got {getattr(self, name)}")
        for name, ok, expected in (("updates_per_step", self.updates_per_step > 0.0, "> 0"),
                                   ("max_flight_time_s", self.max_flight_time_s > 0.0, "> 0"),
                                   ("calibration_share", 0.0 < self.calibration_share <= 1.0, "in (0, 1]"),
                                   ("demo_fin_norm", 0.0 < self.demo_fin_norm <= 1.0, "in (0, 1]"),
                                   ("demo_noise", self.demo_noise >= 0.0, ">= 0"),
                                   ("dagger_lr", self.dagger_lr > 0.0, "> 0")):
            if not ok:
                raise ValueError(f"config field {name} must be {expected}, got {getattr(self, name)!r}")

    def _check_demonstrator_design(self) -> None:
        """The demonstrator LQR's design fields."""
        if self.demo_flare_clearance_ft < 0.0:
            raise ValueError(f"demo_flare_clearance_ft must be >= 0, got {self.demo_flare_clearance_ft}")
        limit, highest = self.demo_alpha_limit_deg, Envelope().alpha_deg[1]
        if limit is not None and not 0.0 < limit < highest:
            raise ValueError(f"demo_alpha_limit_deg must be in (0, {highest:g}) deg, the envelope's alpha, or null, "
                             f"got {limit}")

    def _check_options(self) -> None:
        """The options that only mean something with a demonstrator."""
        if self.demonstrator_labels and self.exploration != "lqr":
            raise ValueError("demonstrator_labels needs exploration 'lqr' (the demonstrator it names)")
        if self.privileged_labels and self.exploration != "lqr":
            raise ValueError("privileged_labels needs exploration 'lqr' (the demonstrator that labels)")
        if self.demonstrator == "lqr-optimal-oracle" and not self.privileged_labels:
            raise ValueError("demonstrator 'lqr-optimal-oracle' is planned on the truth and labels from it: it needs "
                             "privileged_labels")
        if self.handover_share > 0.0 and self.exploration != "lqr":
            raise ValueError("handover_share needs exploration 'lqr' (the demonstrator that flies the handover)")
        if self.dagger_rounds > 0 and not self.demonstrator_labels:
            raise ValueError("dagger_rounds needs demonstrator_labels (the labels its refits regress)")
        if self.footprint_bearings < 4 or self.footprint_nodes < 10:  # glider-compare's bounds on its options
            raise ValueError(f"footprint_bearings must be at least 4 and footprint_nodes at least 10, got "
                             f"{self.footprint_bearings} and {self.footprint_nodes}")
        if self.task == "target" and self.observation != "extended":
            raise ValueError(f"the target task observes 'extended' and its aim point, got observation "
                             f"{self.observation!r}")
        if self.action == "commands" and (self.task != "target" or self.agent.action_scale != 1.0):
            raise ValueError(f"action 'commands' is the target task's, at agent.action_scale 1 (the commands' own "
                             f"scales are controllers.commanded's), got task {self.task!r} and action_scale "
                             f"{self.agent.action_scale}")
        if self.task == "target" and (self.privileged_labels or self.demo_alpha_deg):
            raise ValueError("the target task's guidance reads the aim point from the student's observation and "
                             "flies its own alpha: privileged_labels and demo_alpha_deg are the glide task's")

    def _check_buffer_fits(self) -> None:
        """A replay buffer larger than half this machine's memory is refused before it is allocated."""
        inputs = len(self.feature_names())
        need = ReplayBuffer.bytes_per_transition(inputs, 2) * self.agent.buffer_size
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        if need > memory / 2:
            raise ValueError(f"config field agent.buffer_size {self.agent.buffer_size} needs {need / 2**30:.1f} GiB "
                             f"of replay buffer; this machine has {memory / 2**30:.1f} GiB (at most half is allowed)")

    def feature_names(self) -> tuple[str, ...]:
        """The network's inputs (envs.observations): the observation's, the target task's, or with action
        "commands" the guidance state's."""
        return feature_names(self.observation, self.task, guidance=self.action == "commands")

    def training_launches(self) -> tuple[str, ...]:
        """The launches episodes are flown from, in turn."""
        return self.launches or (self.launch,)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrainConfig:
        """From JSON, every field type-checked (ValueError naming the field) before anything starts."""
        if not isinstance(data, dict):
            raise ValueError(f"a config must be a JSON object, got {type(data).__name__}")
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown config keys {unknown}; valid: {', '.join(sorted(known))}")
        agent = data.get("agent", {})
        if not isinstance(agent, dict):
            raise ValueError(f"config field agent must be an object of DDPGConfig fields, got {agent!r}")
        agent_known = {f.name for f in dataclasses.fields(DDPGConfig)}
        if set(agent) - agent_known:
            valid = ", ".join(sorted(agent_known))
            raise ValueError(f"unknown agent keys {sorted(set(agent) - agent_known)}; valid: {valid}")
        check_field_types(cls, {k: v for k, v in data.items() if k != "agent"})
        check_field_types(DDPGConfig, agent, prefix="agent.")
        fields = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items() if k != "agent"}
        return cls(**{**fields, "agent": config_from_dict(agent)})
