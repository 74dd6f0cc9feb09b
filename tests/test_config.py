"""TrainConfig: every rule a value must meet, checked before anything is built, and the shipped configs meet them."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from glider_rl.common.fields import check_field_types
from glider_rl.rl.ddpg import DDPGConfig, load_checkpoint
from glider_rl.training.config import TrainConfig

REPO = Path(__file__).resolve().parents[1]
BASE = TrainConfig(launch="LC2", reward="range", episodes=2, exploration_steps=40, chunk_size=16,
                   agent=DDPGConfig(buffer_size=5000))


@pytest.mark.parametrize(("field", "value", "message"), [
    ("episodes", -1, "the budget must be positive, got -1"),
    ("episodes", None, "give exactly one budget"),
    ("chunk_size", 0, "chunk_size must be positive, got 0"),
    ("eval_episodes", 0, "eval_episodes must be positive, got 0"),
    ("eval_interval", -1, "eval_interval must be >= 0, got -1"),
    ("demonstrator", "lqr-best", "unknown demonstrator 'lqr-best'; valid: lqr, lqr-integral"),
    ("observation", "pixels", "unknown observation 'pixels'; valid: state, extended, navigation"),
    ("pretrain_batch_size", 0, "pretrain_batch_size must be positive .or null for the agent's own., got 0"),
    ("pretrain_lr", -1.0, "pretrain_lr must be positive"),
    ("demo_flare_clearance_ft", -5.0, "demo_flare_clearance_ft must be >= 0, got -5.0"),
    ("demonstrator_labels", True, "demonstrator_labels needs exploration 'lqr'"),
    ("privileged_labels", True, "privileged_labels needs exploration 'lqr'"),
    ("dagger_rounds", 1, "dagger_rounds needs demonstrator_labels"),
    ("dagger_rounds", -1, "dagger_rounds must be >= 0, got -1"),
    ("dagger_episodes", 0, "dagger_episodes must be positive, got 0"),
    ("dagger_lr", 0.0, r"dagger_lr must be > 0, got 0.0"),
    ("uncertainty", "extreme", "unknown uncertainty level 'extreme'; valid: none, light, moderate, severe, or "
                               "LEVEL-PART"),
    ("uncertainty_mix", ["moderate", "wild"], "unknown uncertainty level 'wild'"),
    ("handover_share", 1.0, r"handover_share must be in \[0, 1\), got 1.0"),
    ("handover_share", 0.5, "handover_share needs exploration 'lqr'"),
    ("handover_energy_ft", [9.0, 3.0], "handover_energy_ft must be .low, high. with 0 <= low <= high"),
    ("launches", ["LC1", "LC9"], "unknown launch condition 'LC9'"),
    ("task", "land", "unknown task 'land'; valid: glide, target"),
    ("task", "target", "the target task observes 'extended' and its aim point, got observation 'state'"),
    ("footprint_bearings", 3, "footprint_bearings must be at least 4 and footprint_nodes at least 10, got 3 and 80"),
    ("updates_per_step", -1.0, r"updates_per_step must be > 0, got -1.0"),
    ("demo_fin_norm", 0.0, r"demo_fin_norm must be in \(0, 1\], got 0.0"),
    ("demo_alpha_limit_deg", 25.0, r"demo_alpha_limit_deg must be in \(0, 20\) deg, the envelope's alpha, or null, "
                                   "got 25.0"),
    ("demonstrator", "lqr-optimal-oracle", "demonstrator 'lqr-optimal-oracle' is planned on the truth and labels "
                                           "from it: it needs privileged_labels"),
    ("agent.policy_delay", 0, "agent.policy_delay must be >= 1, got 0"),
    ("agent.tau", -1.0, r"agent.tau must be in \(0, 1\], got -1.0"),
    ("agent.batch_size", 0, "agent.batch_size must be >= 1, got 0"),
    ("agent.hidden", [0, 0], r"agent.hidden must be layer widths >= 1, got \(0, 0\)"),
    ("agent.gamma", 5.0, r"agent.gamma must be in \[0, 1\), got 5.0"),
    ("agent.buffer_size", 10**13, r"agent.buffer_size 10000000000000 needs \d+\.\d GiB of replay buffer"),
])
def test_a_bad_value_is_refused_naming_its_rule(field: str, value, message: str) -> None:
    """Each of these used to start a run (and fail mid-run, run to NaN actions, or exhaust the memory)."""
    data = json.loads(json.dumps(dataclasses.asdict(BASE)))
    *parent, leaf = field.split(".")
    (data[parent[0]] if parent else data)[leaf] = value
    config = TrainConfig.from_dict(data)  # the types are right: only the value breaks a rule
    with pytest.raises(ValueError, match=message):
        config.validate()


def test_the_target_task_is_demonstrated_by_a_guidance_law_not_an_lqr() -> None:
    target = dataclasses.replace(BASE, task="target", observation="extended", exploration="lqr",
                                 demonstrator="lqr-optimal")
    with pytest.raises(ValueError, match="unknown demonstrator 'lqr-optimal'; valid: mpc, energy"):
        target.validate()
    dataclasses.replace(target, demonstrator="mpc").validate()
    dataclasses.replace(target, exploration="random").validate()  # none flies: the glide's default "lqr" is not asked
    for option in ({"privileged_labels": True}, {"demo_alpha_deg": (2.0,)}):  # a label of the 12-state; an LQR's alpha
        with pytest.raises(ValueError, match="privileged_labels and demo_alpha_deg are the glide task's"):
            dataclasses.replace(target, demonstrator="mpc", **option).validate()
    commanding = dataclasses.replace(target, demonstrator="mpc", action="commands")
    commanding.validate()
    with pytest.raises(ValueError, match=r"action 'commands' is the target task's, at agent\.action_scale 1"):
        dataclasses.replace(commanding, task="glide", demonstrator="lqr").validate()
    with pytest.raises(ValueError, match=r"got task 'target' and action_scale 0\.5"):
        dataclasses.replace(commanding, agent=DDPGConfig(action_scale=0.5)).validate()
    with pytest.raises(ValueError, match="unknown action 'heading'; valid: fins, commands"):
        dataclasses.replace(commanding, action="heading").validate()


@pytest.mark.parametrize(("data", "message"), [
    ({"seed": "x"}, "config field seed must be an integer, got 'x'"),
    ({"seed": True}, "config field seed must be an integer, got True"),
    ({"updates_per_step": float("nan")}, "config field updates_per_step must be a number, got nan"),
    ({"handover_energy_ft": [1.0]}, r"config field handover_energy_ft must be a list of 2 numbers, got \[1.0\]"),
    ({"episodes": 1.5}, "config field episodes must be an integer or null, got 1.5"),
])
def test_a_wrong_type_is_refused_as_a_json_user_reads_it(data: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        check_field_types(TrainConfig, data)


@pytest.mark.parametrize("path", sorted((REPO / "configs").glob("*.json")) + sorted(
    (REPO / "results" / "policies").rglob("train_config.json")), ids=lambda p: str(p.relative_to(REPO)))
def test_shipped_configs_are_train_configs(path: Path) -> None:
    """Every config a README command names is checked as glider-train checks it: its types, then its values."""
    config = TrainConfig.from_dict(json.loads(path.read_text()))
    config.validate()  # ranges, choices, and that its buffer fits this machine
    assert (config.steps or config.episodes) > 0


def test_the_shipped_policy_comes_from_configs_ddpg_json() -> None:
    """results/policies/ddpg/train_config.json is the repo's recipe with the shipped seed, and ddpg.pt says so."""
    recipe = json.loads((REPO / "configs" / "ddpg.json").read_text())
    shipped = json.loads((REPO / "results" / "policies" / "ddpg" / "train_config.json").read_text())
    seed = shipped.pop("seed")
    recipe.pop("seed")
    assert shipped == recipe
    stored = json.loads(load_checkpoint(REPO / "results" / "policies" / "ddpg.pt")["train_config"])
    assert stored["seed"] == seed and stored["observation"] == recipe["observation"]
