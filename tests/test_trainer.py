"""The trainer: files, resume, determinism, calibration, demonstrators, handovers and evaluation."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.rl.ddpg import DDPGConfig, DDPGPolicy, load_checkpoint
from glider_rl.training.collector import episode_seed
from glider_rl.training.config import TrainConfig
from glider_rl.training.trainer import Trainer

REPO = Path(__file__).resolve().parents[1]
TINY = TrainConfig(launch="LC2", reward="range", episodes=2, exploration_steps=40, chunk_size=16,
                   eval_interval=1, checkpoint_interval=1, agent=DDPGConfig(buffer_size=5000))


def train(out: Path, config: TrainConfig = TINY) -> Trainer:
    trainer = Trainer(config, out)
    trainer.run(progress=False)
    return trainer


def test_run_writes_every_file_and_resumes(tmp_path: Path) -> None:
    trainer = train(tmp_path)
    for name in ("last.pt", "best.pt", "progress.csv", "learning_curve.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    progress = pd.read_csv(tmp_path / "progress.csv")
    assert list(progress.columns) == ["kind", "episode", "env_steps", "return", "range_km", "crosstrack_km",
                                      "flight_time_s", "termination", "successes", "best", "wall_s", "miss_m"]
    assert progress.best.tolist() == [False, False, True]  # the only evaluation wrote best.pt
    assert (progress.kind == "train").sum() == 2 and (progress.kind == "eval").sum() == 1  # the final one, once
    assert isinstance(DDPGPolicy.load(tmp_path / "best.pt"), DDPGPolicy)
    resumed = Trainer(replace(TINY, episodes=4), tmp_path)
    resumed.resume()
    assert (resumed.episode, resumed.env_steps, resumed.agent.updates) == (2, trainer.env_steps, trainer.agent.updates)
    resumed.run(progress=False)
    progress = pd.read_csv(tmp_path / "progress.csv")
    assert progress[progress.kind == "train"].episode.tolist() == [1, 2, 3, 4]
    assert load_checkpoint(tmp_path / "last.pt")["episode"] == 4


def test_same_seed_same_first_episodes(tmp_path: Path) -> None:
    config = replace(TINY, episodes=4, exploration_steps=20)
    runs = [pd.read_csv(train(tmp_path / name, config).files.progress).drop(columns="wall_s") for name in "ab"]
    pd.testing.assert_frame_equal(runs[0], runs[1])
    other = pd.read_csv(train(tmp_path / "c", replace(config, seed=1)).files.progress)
    assert not other["return"].equals(runs[0]["return"])


def test_paper_reward_is_calibrated_from_exploration(tmp_path: Path) -> None:
    trainer = train(tmp_path, replace(TINY, reward="paper", calibration_share=0.02))
    weights = trainer.reward_weights
    assert weights is not None and len(weights) == 10 and weights != [1.0] * 10
    assert trainer.env.reward_fn.config.weights == tuple(weights)


def test_resume_refuses_another_runs_checkpoint(tmp_path: Path) -> None:
    first = Trainer(TINY, tmp_path)
    first.run(progress=False)
    with pytest.raises(ValueError, match=r"another run's checkpoint; differs in reward \('range' in last.pt, "
                                         r"'paper' now\)"):
        Trainer(replace(TINY, reward="paper"), tmp_path).resume()
    Trainer(replace(TINY, episodes=(TINY.episodes or 0) + 1), tmp_path).resume()  # a longer budget continues it


def test_a_run_from_before_a_field_was_added_resumes_with_its_default(tmp_path: Path) -> None:
    """last.pt of a glider-train older than the target task has no task, footprint_bearings or footprint_nodes: it
    was a glide run with the default footprint, and it resumes as one (a target run does not)."""
    import json

    Trainer(TINY, tmp_path).run(progress=False)
    state = torch.load(tmp_path / "last.pt", weights_only=False)
    config = json.loads(state["train_config"])
    for name in ("task", "footprint_bearings", "footprint_nodes"):
        del config[name]
    state["train_config"] = json.dumps(config)
    torch.save(state, tmp_path / "last.pt")
    Trainer(TINY, tmp_path).resume()
    with pytest.raises(ValueError, match=r"differs in footprint_bearings \(36 in last.pt, 8 now\)"):
        Trainer(replace(TINY, task="target", observation="extended", footprint_bearings=8, footprint_nodes=30),
                tmp_path).resume()


def test_lqr_demonstrations_pretrain_the_actor(tmp_path: Path) -> None:
    config = replace(TINY, episodes=1, exploration="lqr", exploration_steps=300, pretrain_steps=300,
                     max_flight_time_s=30.0, agent=DDPGConfig(buffer_size=5000, action_scale=0.4))
    trainer = train(tmp_path, config)
    batch = trainer.buffer.sample(256, np.random.default_rng(0))
    trainer.agent.actor.eval()
    with torch.no_grad():
        error = torch.mean((trainer.agent.actor(batch.obs) - batch.advice) ** 2).item()
    assert error < 0.2 * torch.var(batch.advice).item() + 1e-3  # it learned the demonstrator's fins
    assert trainer.agent.updates == 300  # the critic warm-up, and no RL step before the first chunk
    with pytest.raises(ValueError, match="unknown exploration 'expert'"):
        Trainer(replace(TINY, exploration="expert"), tmp_path / "x")


def test_pretraining_has_its_own_batch_and_annealed_rate(tmp_path: Path, monkeypatch) -> None:
    """pretrain_batch_size and pretrain_lr: the cloning steps sample that many, at a rate falling from pretrain_lr
    to 0 (cosine); the critic warm-up and learning use the agent's batch, and the actor goes on at actor_lr."""
    from glider_rl.rl.buffer import ReplayBuffer

    sizes, rates = [], []
    sample = ReplayBuffer.sample
    monkeypatch.setattr(ReplayBuffer, "sample", lambda self, n, rng: sizes.append(n) or sample(self, n, rng))
    from glider_rl.rl.ddpg import DDPG

    pretrain = DDPG.pretrain_actor
    monkeypatch.setattr(DDPG, "pretrain_actor", lambda self, batch, optimiser: rates.append(
        self.actor_opt.param_groups[0]["lr"]) or pretrain(self, batch, optimiser))
    config = replace(TINY, episodes=1, exploration="lqr", exploration_steps=100, pretrain_steps=50,
                     pretrain_batch_size=128, pretrain_lr=1e-2, max_flight_time_s=12.0,
                     agent=DDPGConfig(buffer_size=5000, actor_lr=3e-4))
    trainer = train(tmp_path, config)
    assert sizes[:50] == [128] * 50 and set(sizes[50:]) == {64}
    assert rates[0] == pytest.approx(1e-2) and rates[25] == pytest.approx(5e-3) and rates[-1] < 1e-4
    assert trainer.agent.actor_opt.param_groups[0]["lr"] == pytest.approx(3e-4)


def test_a_step_budget_ends_on_its_step(tmp_path: Path) -> None:
    """45 steps asked: the episode in flight is truncated at step 45 (bootstrapped), not flown to its end."""
    trainer = train(tmp_path, replace(TINY, episodes=None, steps=45, exploration_steps=20))
    assert trainer.env_steps == 45
    progress = pd.read_csv(tmp_path / "progress.csv")
    assert progress[progress.kind == "train"].env_steps.max() == 45


def test_the_trainer_leaves_torch_process_settings_alone(tmp_path: Path) -> None:
    threads = torch.get_num_threads()
    torch.use_deterministic_algorithms(False)
    train(tmp_path, replace(TINY, torch_threads=threads + 1))
    assert torch.get_num_threads() == threads and not torch.are_deterministic_algorithms_enabled()


def test_the_demonstrator_flies_the_exploration(tmp_path: Path) -> None:
    """exploration "lqr" with demonstrator lqr-glide: the stored fins are that controller's (no noise)."""
    from glider_rl.controllers.lqr import make_lqr

    config = replace(TINY, episodes=1, exploration="lqr", demonstrator="lqr-glide", demo_noise=0.0,
                     exploration_steps=30, max_flight_time_s=3.0)
    trainer = train(tmp_path, config)
    glide = make_lqr("lqr-glide", "LC2")
    obs, _ = GliderEnv(launch="LC2", reward="range", max_flight_time_s=3.0).reset(
        seed=episode_seed(config.seed, 0))
    np.testing.assert_allclose(trainer.buffer.action[0], np.clip(glide(obs), -1.0, 1.0), atol=1e-6)


def test_launches_are_taken_in_turn_with_each_launchs_optimal_demonstrator(tmp_path: Path, monkeypatch) -> None:
    """launches LC1, LC2: episode i flies from launches[i % 2], the demonstrations are lqr-optimal's for that launch
    (its plan of the nominal launch), and the evaluation covers both launches."""
    from glider_rl.controllers.lqr import make_lqr

    config = replace(TINY, launches=("LC1", "LC2"), episodes=2, exploration="lqr", demonstrator="lqr-optimal",
                     demo_noise=0.0, exploration_steps=40, max_flight_time_s=2.0, eval_episodes=2)
    trainer = train(tmp_path, config)
    for episode, launch in enumerate(("LC1", "LC2")):
        env = GliderEnv(launch=launch, reward="range", max_flight_time_s=2.0)
        obs, _ = env.reset(seed=episode_seed(config.seed, episode))
        first = episode * 20  # 20 steps of 0.1 s per 2 s episode
        np.testing.assert_array_equal(trainer.buffer.obs[first], features_of(obs))
        np.testing.assert_allclose(trainer.buffer.action[first], np.clip(make_lqr("lqr-optimal", launch)(obs),
                                                                        -1.0, 1.0), atol=1e-6)
    assert [env.launch.name for env in trainer.eval_envs] == ["LC1", "LC2"]
    from glider_rl.sim.launch import LAUNCH_CONDITIONS, LaunchCondition

    east = LaunchCondition("EAST", altitude_ft=35_500.0, mach=0.85, alpha_deg=0.0, heading_deg=90.0)
    monkeypatch.setitem(LAUNCH_CONDITIONS, "EAST", east)
    with pytest.raises(ValueError, match="launches LC1, EAST have different headings; one policy flies one course"):
        Trainer(replace(TINY, launches=("LC1", "EAST")), tmp_path / "x")


def test_the_demonstrator_labels_every_state_the_agent_visits(tmp_path: Path) -> None:
    """demonstrator_labels: after exploration the agent flies, and each transition's advice is the demonstrator's
    noise-free action at that state (DAgger), its integral reset at each glide; exploration transitions carry it
    too, beside the noisy action taken."""
    from glider_rl.controllers.lqr import make_lqr

    config = replace(TINY, episodes=None, steps=160, exploration="lqr", demonstrator="lqr-glide", exploration_steps=40,
                     demo_noise=0.05, max_flight_time_s=8.0, demonstrator_labels=True, chunk_size=8)
    trainer = train(tmp_path, config)
    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=8.0)
    actions, advice = trainer.buffer.action[:160], trainer.buffer.advice[:160]
    episode, ended = 0, True
    for i in range(160):  # the buffer's states, rebuilt by flying its actions: advice = a fresh LQR's there
        if ended:
            glide = make_lqr("lqr-glide", "LC2")
            obs, _ = env.reset(seed=episode_seed(config.seed, episode))
            episode += 1
        np.testing.assert_allclose(advice[i], np.clip(glide(obs), -1.0, 1.0), atol=1e-6, err_msg=f"step {i}")
        obs, _, terminated, truncated, _ = env.step(actions[i])
        ended = terminated or truncated
    assert episode >= 2
    assert np.abs(actions[:40] - advice[:40]).max() > 0.02  # the noise taken, not cloned
    assert np.abs(actions[40:] - advice[40:]).max() > 0.01  # the agent's own actions, labelled


def test_handover_episodes_start_where_the_demonstrator_left_the_glide(tmp_path: Path) -> None:
    """handover_share: after exploration the demonstrator flies the glide, unrecorded, down to the energy height drawn
    for the episode, and the agent's first stored state is just below it; the glide's time includes the handover."""
    from glider_rl.envs.observations import EXTENDED_FEATURE_NAMES

    config = replace(TINY, episodes=3, observation="extended", exploration="lqr", demonstrator="lqr-glide",
                     handover_share=0.9, handover_energy_ft=(30_000.0, 36_000.0), chunk_size=1)
    trainer = train(tmp_path, config)
    rows = [r for r in trainer.rows if r["kind"] == "train"]
    energy = EXTENDED_FEATURE_NAMES.index("energy_height")
    handed = 0
    for episode in (1, 2):  # the first episode starts in exploration: a whole glide
        draw = np.random.default_rng([config.seed, 2, episode])
        if draw.random() >= config.handover_share:
            continue
        handed += 1
        handover_ft = draw.uniform(*config.handover_energy_ft)
        first = rows[episode - 1]["env_steps"]  # the episode's first stored transition
        assert handover_ft - 50.0 < trainer.buffer.obs[first, energy] <= handover_ft  # about 6 ft per step
        agent_s = (rows[episode]["env_steps"] - first) * 0.1
        assert rows[episode]["flight_time_s"] > agent_s + 60.0  # the demonstrator flew the first minute or more
    assert handed >= 1


def features_of(obs: np.ndarray) -> np.ndarray:
    from glider_rl.envs.observations import features

    return features(obs, 0.0)


@pytest.mark.parametrize(("observation", "inputs"), [("extended", 16), ("navigation", 18)])
def test_extended_observation_trains_and_flies_in_compare(tmp_path: Path, observation: str, inputs: int) -> None:
    """The 16 extended features (18 with navigation) in the buffer and the checkpoint; glider-compare builds the
    matching env."""
    from glider_rl.cli import compare_main
    from glider_rl.envs.observations import feature_names, features

    trainer = train(tmp_path / "run", replace(TINY, observation=observation, condition="random-wind"))
    assert trainer.buffer.obs.shape[1] == len(feature_names(observation)) == inputs
    env = GliderEnv(launch="LC2", observation=observation, condition="random-wind")
    obs, _ = env.reset(seed=episode_seed(TINY.seed, 0))
    np.testing.assert_array_equal(trainer.buffer.obs[0], features(obs, 0.0))
    assert load_checkpoint(tmp_path / "run" / "best.pt")["env"]["observation"] == observation
    out = tmp_path / "cmp"
    assert compare_main(["--controllers", "learned", "--policy", str(tmp_path / "run" / "best.pt"), "--launch", "LC2",
                         "--runs", "1", "--max-flight-time-s", "5", "--limit", "none", "--figures", "none",
                         "--quiet", "--out", str(out)]) == 0
    assert set(pd.read_csv(out / "summary.csv").controller) == {"ddpg"}


def test_range_metric_ranks_successes_first_and_always_keeps_a_best(tmp_path: Path) -> None:
    """No evaluation of an untrained agent succeeds: best.pt is still written (the fewest failures, then range)."""
    trainer = train(tmp_path, replace(TINY, best_metric="range_km"))
    evals = pd.read_csv(tmp_path / "progress.csv").query("kind == 'eval'")
    assert (tmp_path / "best.pt").is_file() and (evals.termination != "ground").all()
    assert trainer.best_score == pytest.approx(evals.range_km.max())
    assert (evals.successes == 0).all() and evals.best.sum() >= 1


def test_eval_interval_zero_ships_the_last_actor_and_evaluations_do_not_change_training(tmp_path: Path) -> None:
    """eval_interval 0: one evaluation, at the end, so best.pt is the final actor; and that actor is the one a run
    evaluated after every episode ends with (evaluation glides touch neither the agent nor the training envs), on
    a config with the robust recipes' parts: drawn aircraft and sensors, turbulence, dispersion, DAgger labels."""
    config = replace(TINY, episodes=3, exploration_steps=20, exploration="lqr",
                     demonstrator="lqr-optimal", demonstrator_labels=True, privileged_labels=True,
                     uncertainty="moderate", condition="random-wind+turbulence", dispersion=True,
                     observation="navigation", pretrain_steps=10, max_flight_time_s=3.0, eval_episodes=2)
    train(tmp_path / "every", config)
    train(tmp_path / "final", replace(config, eval_interval=0))
    evals = [pd.read_csv(tmp_path / name / "progress.csv").query("kind == 'eval'") for name in ("every", "final")]
    assert len(evals[0]) == 3 and evals[1].episode.tolist() == [3]
    shipped = load_checkpoint(tmp_path / "final" / "best.pt")["agent"]["actor"]
    for run in ("final", "every"):
        last = load_checkpoint(tmp_path / run / "last.pt")["agent"]["actor"]
        assert all(torch.equal(last[key], shipped[key]) for key in shipped), run
    assert evals[0].iloc[-1]["return"] == evals[1].iloc[-1]["return"]


DAGGER = replace(TINY, episodes=3, exploration_steps=20, exploration="lqr", demonstrator="lqr-optimal",
                 demonstrator_labels=True, pretrain_steps=10, max_flight_time_s=3.0, eval_interval=0,
                 dagger_rounds=1, dagger_episodes=2, dagger_fit_steps=200, dagger_lr=1e-3)


def _actor(state: dict) -> torch.nn.Module:
    from glider_rl.rl.ddpg import Actor, config_from_dict

    agent = state["agent"]
    actor = Actor(agent["obs_dim"], agent["act_dim"], config_from_dict(agent["config"]))
    actor.load_state_dict(agent["actor"])
    return actor.eval()


def test_a_dagger_round_flies_the_final_actor_without_noise_and_refits_it_to_the_labels(tmp_path: Path) -> None:
    """dagger_rounds: after the budget, the actor's own noise-free glides are labelled and stored, and the refit
    brings the actor closer to those labels; best.pt (eval_interval 0) is the refitted actor."""
    before = train(tmp_path / "budget", replace(DAGGER, dagger_rounds=0))
    actor_before = _actor(load_checkpoint(tmp_path / "budget" / "last.pt"))
    after = train(tmp_path / "round", DAGGER)
    rows = pd.read_csv(tmp_path / "round" / "progress.csv")
    assert rows.kind.tolist() == ["train"] * 3 + ["dagger"] * 2 + ["eval"] and after.dagger_round == 1
    new = slice(before.buffer.size, after.buffer.size)
    assert after.buffer.size - before.buffer.size == round(rows.query("kind == 'dagger'").flight_time_s.sum() * 10)
    obs, advice = torch.from_numpy(after.buffer.obs[new]), torch.from_numpy(after.buffer.advice[new])
    with torch.no_grad():
        np.testing.assert_allclose(after.buffer.action[new], actor_before(obs).numpy(), atol=1e-6)
        refitted = _actor(load_checkpoint(tmp_path / "round" / "best.pt"))
        error_before = torch.nn.functional.mse_loss(actor_before(obs), advice).item()
        error_after = torch.nn.functional.mse_loss(refitted(obs), advice).item()
    assert error_after < 0.5 * error_before, (error_before, error_after)


def test_a_finished_run_extended_by_dagger_rounds_equals_one_trained_with_them(tmp_path: Path) -> None:
    """glider-train --resume --dagger-rounds N: the rounds may be added to a finished run (its budget is spent the
    same way), and the result is the run trained with them, its round flown here in this process and there on two
    worker processes (jobs 2); once a round has run, the budget may not grow."""
    train(tmp_path / "with", DAGGER)
    train(tmp_path / "extended", replace(DAGGER, dagger_rounds=0))
    extended = Trainer(DAGGER, tmp_path / "extended", jobs=2)
    extended.resume()
    assert not extended.finished()
    extended.run(progress=False)
    states = [load_checkpoint(tmp_path / name / "last.pt") for name in ("with", "extended")]
    actors, buffers = [state["agent"]["actor"] for state in states], [state["buffer"] for state in states]
    assert all(torch.equal(actors[0][key], actors[1][key]) for key in actors[0])
    assert all(np.array_equal(buffers[0][key], buffers[1][key]) for key in buffers[0])
    with pytest.raises(ValueError, match=r"differs in episodes \(3 in last.pt, 4 now\)"):
        Trainer(replace(DAGGER, episodes=4), tmp_path / "with").resume()


def test_the_target_task_learns_from_guidance_labels_and_flies_in_compare(tmp_path: Path) -> None:
    """task "target": each episode aims at a point drawn in the footprint, the network reads the 21 target features,
    the energy guidance labels every state (DAgger), a row's miss_m is the distance to the aim point at the end;
    glider-compare --task target flies the checkpoint."""
    from glider_rl.cli import compare_main
    from glider_rl.controllers.guidance import make_guidance
    from glider_rl.dynamics.footprint import FootprintConfig
    from glider_rl.envs.observations import TARGET_FEATURE_NAMES, features
    from glider_rl.envs.target import TargetConfig, TargetEnv

    config = replace(TINY, episodes=None, steps=120, task="target", observation="extended", exploration="lqr",
                     demonstrator="energy", demonstrator_labels=True, exploration_steps=40, max_flight_time_s=6.0,
                     chunk_size=8, updates_per_step=0.1, footprint_bearings=8, footprint_nodes=30)  # test_footprint's
    trainer = train(tmp_path / "run", config)
    env = TargetEnv(launch="LC2", reward="range", max_flight_time_s=6.0,
                    target=TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30)))
    scale, guidance = trainer.collector.action_scale, make_guidance("energy", "LC2", env.sim)
    ends, episode, ended = [], 0, True
    for i in range(120):  # the buffer's states, rebuilt by flying its actions: advice = the reset guidance's there
        if ended:
            guidance.reset()
            obs, _ = env.reset(seed=episode_seed(config.seed, episode))
            episode += 1
        np.testing.assert_array_equal(trainer.buffer.obs[i], features(obs, 0.0))
        np.testing.assert_allclose(trainer.buffer.advice[i], np.clip(guidance(obs) / scale, -1.0, 1.0), atol=1e-6,
                                   err_msg=f"step {i}")
        obs, _, terminated, truncated, info = env.step(trainer.buffer.action[i] * scale)
        ended = terminated or truncated or i == 119  # the budget's last step ends the last episode
        if ended:
            ends.append(info["miss_m"])
    assert trainer.buffer.obs.shape[1] == len(TARGET_FEATURE_NAMES) == 21
    rows = [r for r in trainer.rows if r["kind"] == "train"]
    assert [r["miss_m"] for r in rows] == pytest.approx(ends, rel=1e-9)  # 6 s in: still kilometres from the aim
    assert min(ends) > 1_000.0 and not any(r["successes"] for r in rows)
    out = tmp_path / "cmp"
    assert compare_main(["--task", "target", "--controllers", "learned", "--policy", str(tmp_path / "run" / "best.pt"),
                         "--launch", "LC2", "--runs", "1", "--max-flight-time-s", "5", "--footprint-bearings", "8",
                         "--footprint-nodes", "30", "--figures", "none", "--quiet", "--out", str(out)]) == 0
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary.controller) == ["ddpg"] and summary.miss_m.iloc[0] > 1_000.0


def test_a_commanding_policy_learns_the_guidance_laws_commands_and_flies_in_compare(tmp_path: Path) -> None:
    """action "commands": the buffer holds the guidance features and the heading and alpha offset the network
    commanded, the labels are the energy guidance's own commands before their limits (its targets, through
    CommandedFlight.label), lqr-glide flies them; glider-compare loads the checkpoint with its inner loop."""
    from glider_rl.cli import compare_main
    from glider_rl.controllers.commanded import commanded_flight
    from glider_rl.controllers.guidance import make_guidance
    from glider_rl.dynamics.footprint import FootprintConfig
    from glider_rl.envs.observations import GUIDANCE_FEATURE_NAMES, features
    from glider_rl.envs.target import TargetConfig, TargetEnv

    config = replace(TINY, episodes=None, steps=56, task="target", action="commands", observation="extended",
                     exploration="lqr", demonstrator="energy", demonstrator_labels=True, exploration_steps=20,
                     max_flight_time_s=3.0, chunk_size=8, updates_per_step=0.1, footprint_bearings=8,
                     footprint_nodes=30)  # test_footprint's
    trainer = train(tmp_path / "run", config)
    assert trainer.buffer.obs.shape[1] == len(GUIDANCE_FEATURE_NAMES) == 12  # the guidance state, no attitude
    env = TargetEnv(launch="LC2", reward="range", max_flight_time_s=3.0,
                    target=TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30)))
    guidance, flight = make_guidance("energy", "LC2", env.sim), commanded_flight("LC2", env.sim)
    episode, ended = 0, True
    for i in range(56):  # the buffer's states (7 whole chunks), rebuilt by flying its commands through the inner loop
        if ended:
            guidance.reset()
            flight.reset()
            obs, _ = env.reset(seed=episode_seed(config.seed, episode))
            episode += 1
        np.testing.assert_array_equal(trainer.buffer.obs[i], features(obs, 0.0, guidance=True))
        guidance(obs)
        np.testing.assert_allclose(trainer.buffer.advice[i], flight.label(obs, guidance.targets), atol=1e-6,
                                   err_msg=f"step {i}")
        obs, _, terminated, truncated, _ = env.step(flight.fins(obs, trainer.buffer.action[i]))
        ended = terminated or truncated or i == 55
    # after exploration the agent flew its own commands, labelled with the law's (a turn toward the aim point)
    assert not np.allclose(trainer.buffer.action[20:56], trainer.buffer.advice[20:56], atol=0.1)
    assert np.abs(trainer.buffer.advice[:56, 0]).max() > 0.1
    assert load_checkpoint(tmp_path / "run" / "best.pt")["action"] == "commands"
    out = tmp_path / "cmp"
    assert compare_main(["--task", "target", "--controllers", "learned", "--policy", str(tmp_path / "run" / "best.pt"),
                         "--launch", "LC2", "--runs", "1", "--max-flight-time-s", "5", "--footprint-bearings", "8",
                         "--footprint-nodes", "30", "--figures", "none", "--quiet", "--out", str(out)]) == 0
    summary = pd.read_csv(out / "summary.csv")  # 5 s flown by the LQR in the envelope (as fins: out of it in 0.8 s)
    assert list(summary.controller) == ["ddpg"] and summary.termination.iloc[0] == "truncated"
