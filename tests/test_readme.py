"""The README's numbers are their sources' numbers: the demo table is what `make demo` writes, the shipped policy's
tables are its matrix and sweep files; and its code samples run as written."""

from __future__ import annotations

import math
import re
import shlex
import subprocess
import sys
import textwrap
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
README = (REPO / "README.md").read_text()
POLICY = REPO / "results" / "policies" / "ddpg"
LEARNED = "robust-limit"  # the demo's --label: the main policy's rows
DDPG_TOLERANCE_PCT = 1.5  # the torch policy's glide lands elsewhere on another CPU; the LQR rows must match exactly


def table_after(marker: str) -> list[list[str]]:
    """The cells of the first Markdown table after the line holding ``marker`` (header and rule left out)."""
    lines = README[README.index(marker):].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]])
    return rows


DEMO_LAUNCH = "LC2"  # the demo's rows checked by a fresh run: a run's seed is its launch's, condition's and index's
# (evaluation.scenarios.scenario_seed), so one launch's rows are those of the whole demo, at half the test's time


def demo_command(out: Path) -> list[str]:
    """The Makefile's demo comparison at ``DEMO_LAUNCH``, into ``out`` (no figures: they are not in summary.md)."""
    recipe = (REPO / "Makefile").read_text().replace("\\\n", " ")
    line = next(row for row in recipe.splitlines() if "glider-compare" in row)
    argv = shlex.split(line.replace("$(BIN)/", ""))
    argv[argv.index("--out") + 1] = str(out)
    launches = argv.index("--launch")
    assert DEMO_LAUNCH in argv[launches + 1:launches + 3], argv  # the Makefile's demo still flies it
    argv[launches + 1:launches + 3] = [DEMO_LAUNCH]
    return [str(Path(sys.executable).parent / argv[0]), *argv[1:], "--figures", "none", "--quiet"]


@pytest.fixture(scope="module")
def demo_summary(tmp_path_factory: pytest.TempPathFactory) -> list[list[str]]:
    out = tmp_path_factory.mktemp("demo") / "demo"
    done = subprocess.run(demo_command(out), cwd=REPO, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr
    lines = (out / "summary.md").read_text().splitlines()[2:]
    return [[cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]] for line in lines]


def test_the_demo_table_is_what_make_demo_writes(demo_summary) -> None:
    table = table_after("What it wrote to `results/demo/summary.md`")
    assert {row[1] for row in table} == {"LC1", "LC2"} and len(table) == 20  # 5 controllers x 2 launches x 2 conditions
    shown = [row for row in table if row[1] == DEMO_LAUNCH]
    assert [row[:4] for row in shown] == [row[:4] for row in demo_summary]
    for readme, written in zip(shown, demo_summary, strict=True):
        if readme[0] == LEARNED:  # success and failures as written, % of limit to the tolerance
            assert readme[4] == written[4] and readme[-1] == written[-1], (readme, written)
            assert float(readme[6]) == pytest.approx(float(written[6]), abs=DDPG_TOLERANCE_PCT), (readme, written)
        else:
            assert readme == written


def test_the_matrix_table_is_matrix_stats_csv() -> None:
    stats = pd.read_csv(POLICY / "matrix_stats.csv").set_index(["controller", "launch", "condition"])
    shown = table_after("**`ddpg.pt` on the issue-11 matrix**")
    controllers = ("ddpg", "lqr-integral", "lqr-glide", "lqr-optimal")
    assert len(shown) == 10
    for row in shown:
        launch, condition = row[0].split(" ", 1)
        for controller, cell in zip(controllers, row[1:], strict=True):
            s = stats.loc[(controller, launch, condition)]
            assert cell == f"{s.success_rate:.0%}".replace("%", " %") + \
                f" · {s.range_mean_km:.1f} ({s.range_pct_of_limit_mean:.1f})", (row[0], controller)


def test_the_seed_table_is_sweep_csv() -> None:
    sweep = pd.read_csv(POLICY / "sweep.csv").set_index("seed")
    shown = table_after("The same recipe, all five seeds")
    assert [int(row[0]) for row in shown] == list(sweep.index)
    for row in shown:
        trial = sweep.loc[int(row[0])]
        for column, launch in ((2, "LC1"), (3, "LC2")):
            km, pct = trial[f"range_km_{launch}_calm"], trial[f"pct_of_limit_{launch}_calm"]
            assert row[column] == f"{km:.1f} / {pct:.1f}", (row[0], launch)
        ranges = trial[[c for c in sweep.columns if c.startswith("range_km_")]]
        assert row[5] == f"{ranges.min():.1f}"
        assert row[6:9] == [f"{trial[c] / 60:.1f}" for c in ("wall_s", "time_to_policy_s", "time_to_best_s")]


def test_the_matrix_bullets_are_read_off_matrix_stats_csv() -> None:
    stats = pd.read_csv(POLICY / "matrix_stats.csv").set_index(["controller", "launch", "condition"])
    ahead = (stats.loc["ddpg"].range_mean_km - stats.loc["lqr-glide"].range_mean_km).sort_values()
    assert f"by {ahead.iloc[0]:.1f} km (LC2 `random-wind+turbulence`) to\n  {ahead.iloc[-1]:.1f} km" in README
    pct = stats.range_pct_of_limit_mean
    short = [pct[("lqr-optimal", launch, "calm")] - pct[("ddpg", launch, "calm")] for launch in ("LC1", "LC2")]
    assert f"{min(short):.1f}–{max(short):.1f} points short of\n  `lqr-optimal`" in README
    winds = [(launch, wind) for launch in ("LC1", "LC2") for wind in ("random-wind", "random-wind+turbulence")]
    ddpg, optimal = ([pct[(c, *cell)] for cell in winds] for c in ("ddpg", "lqr-optimal"))
    assert f"({min(ddpg):.1f}–{max(ddpg):.1f} % against\n  {min(optimal):.1f}–{max(optimal):.1f} %)" in README


@pytest.mark.parametrize(("marker", "table"), [("**Degradation**", "robustness.md"),
                                             ("**Where `moderate` costs", "oracle_teacher/parts.md")])
def test_the_degradation_tables_are_their_files(marker: str, table: str) -> None:
    written = (REPO / "results" / "robustness" / table).read_text().splitlines()[2:]
    rows = [[cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]] for line in written]
    assert table_after(marker) == rows


@pytest.mark.parametrize(("marker", "table"), [("Four seeds of the recipe on the matrix above", "seeds.csv"),
                                             ("seeds** of `configs/robust-oracle.json`", "oracle_teacher/seeds.csv"),
                                             ("`configs/robust-authority.json`, seeds", "authority/seeds.csv"),
                                             ("`configs/robust-final.json`, seeds", "final/seeds.csv"),
                                             ("**20 runs per cell** at `moderate`", "final/seeds20.csv"),
                                             ("`configs/robust-dagger.json`, 20 runs per cell", "dagger/seeds20.csv"),
                                             ("**`configs/robust-limit.json`, five seeds", "limit/seeds20.csv")])
def test_the_robust_seed_tables_are_their_csv(marker: str, table: str) -> None:
    """Each level's success and % of limit ("not flown" where the seed's row has none), then (where the table has it)
    calm air at none, then wall minutes."""
    seeds = pd.read_csv(REPO / "results" / "robustness" / table).set_index("seed")
    shown = table_after(marker)
    assert [int(row[0]) for row in shown] == list(seeds.index)
    calm = ["pct_of_limit_none_calm"] if "pct_of_limit_none_calm" in seeds else []
    levels = [lv for lv in ("none", "light", "moderate", "severe") if f"success_{lv}" in seeds]
    for row in shown:
        s = seeds.loc[int(row[0])]
        assert row[1:1 + len(levels)] == [f"{s[f'success_{lv}']:.0%} · {s[f'pct_of_limit_{lv}']:.1f}"
                                          if pd.notna(s[f"success_{lv}"]) else "not flown" for lv in levels]
        assert row[1 + len(levels):] == [f"{s[c]:.1f}" for c in (*calm, "wall_min")]


def test_the_footprint_table_is_the_footprint_reports_and_the_limits() -> None:
    import json

    from glider_rl.dynamics.optimal import limit, wind_for

    rows = table_after("**Footprints**")
    assert len(rows) == 4
    for launch, air, along, limit_km, shortest, area, solve_s in rows:
        report = json.loads((REPO / "results" / "footprint" / f"{launch}_{air}" / "report.json").read_text())
        assert [along, shortest, area, solve_s] == [f"{report['along_course_km']:.3f}", f"{report['min_range_km']:.3f}",
                                                    f"{report['area_km2']:.0f}", f"{report['solve_time_s']:.1f}"]
        assert limit_km == f"{limit(launch, wind_for(air)).range_km:.3f}"
        assert abs(float(along) / float(limit_km) - 1.0) < 2e-3  # issue 25: the along-course point is the limit


@pytest.mark.parametrize(("marker", "folder"), [("**Glides to aim points**", "target"),
                                              ("**Model-predictive glides to aim points**", "target/mpc"),
                                              ("**Model-predictive glides with sensors**", "target/mpc/lqg"),
                                              ("**Seed 1's best.pt on ten calm runs**", "target/learned")])
def test_the_target_tables_are_their_summary_md(marker: str, folder: str) -> None:
    written = (REPO / "results" / folder / "summary.md").read_text().splitlines()[2:]
    rows = [[cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]] for line in written]
    assert table_after(marker) == rows


def python_blocks() -> list[str]:
    """The README's ```python blocks, in order, dedented (one is inside a bullet)."""
    blocks = re.findall(r"^( *)```python\n(.*?)^\1```", README, flags=re.M | re.S)
    return [textwrap.dedent("\n".join(line[len(indent):] for line in body.splitlines())) for indent, body in blocks]


def test_the_readme_code_samples_run_as_written(tmp_path: Path, monkeypatch) -> None:
    """Every Python sample, in order and in one namespace (a later one uses an earlier one's imports), in a
    scratch folder; then what they promise: a trimmed glide flown to the ground, the env's first step, the
    top-level LQR glide and its trajectory CSV with units in the column names."""
    monkeypatch.chdir(tmp_path)
    blocks = python_blocks()
    assert len(blocks) == 6, "a sample was added or removed: say here what it should do"
    namespace: dict = {"__name__": "readme"}  # the SB3 script's training is under its __main__ guard: see below
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)  # the README's own code
    assert namespace["sim"].h_agl_ft <= 0.0 and namespace["x"][9] < 100.0  # the trimmed glide reached the ground
    assert namespace["info"]["reward_terms"] and math.isfinite(namespace["reward"])
    summary = namespace["episode"].summary
    assert summary.termination == "ground" and summary.range_km > 80.0 and abs(summary.crosstrack_km) < 1.0
    written = pd.read_csv(tmp_path / "lqr_lc2.csv")
    assert {"t_s", "h_ft", "alpha_deg", "rcf_deg"} <= set(written.columns) and len(written) > 1000
    # the target task's sample: the aim point 63 km away, reachable with a margin
    assert float(namespace["distance_ft"]) * 0.3048 == pytest.approx(math.hypot(60_000.0, 20_000.0), rel=1e-3)
    assert float(namespace["margin_ft"]) > 0.0 and namespace["aim_info"]["aim_reachable"] is True


def test_the_readme_sb3_script_trains_as_a_script(tmp_path: Path) -> None:
    """The SB3 sample run as what it is, a script (its subprocess envs import it), on a budget of 300 steps."""
    script = next(block for block in python_blocks() if "SubprocVecEnv" in block)
    assert "total_timesteps=200_000" in script
    (tmp_path / "train_sac.py").write_text(script.replace("total_timesteps=200_000", "total_timesteps=300"))
    done = subprocess.run([sys.executable, "train_sac.py"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (tmp_path / "sac.zip").stat().st_size > 10_000 and (tmp_path / "vecnormalize.pkl").is_file()


@pytest.mark.parametrize(("marker", "folder"), [("**From scratch on the first rung**", "ladder"),
                                              ("**PPO from scratch up the ladder**", "ladder/ppo"),
                                              ("**The glide from scratch**", "ladder/glide"),
                                              ("**The first recipe**", "ladder/glide-800k"),
                                              ("**The paper's DDPG on every rung**", "ladder/ddpg")])
def test_the_benchmark_tables_are_their_summary_md(marker: str, folder: str) -> None:
    written = (REPO / "results" / folder / "summary.md").read_text().splitlines()[4:]
    rows = [[cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]] for line in written]
    assert table_after(marker) == rows


@pytest.mark.parametrize(("marker", "folder"), [("**Every seed of the glide from scratch on the goal's matrix**",
                                               "ladder/glide"),
                                              ("**Every seed of the first recipe on the goal's matrix**",
                                               "ladder/glide-800k"),
                                              ("**`batch-3m` on the goal's matrix**", "ladder/glide-pilots/batch-3m"),
                                              ("**`launch-wide` on the goal's matrix**",
                                               "ladder/glide-pilots/launch-wide"),
                                              ("**`low-altitude`'s final models on the goal's matrix**",
                                               "ladder/glide-pilots/low-altitude")])
def test_the_scratch_matrix_is_matrix_stats_csv(marker: str, folder: str) -> None:
    stats = pd.read_csv(REPO / "results" / folder / "matrix_stats.csv")
    stats = stats.set_index(["controller", "launch", "condition"])
    shown = table_after(marker)
    cells = [(launch, condition) for launch in ("LC1", "LC2") for condition in ("calm", "random-wind+turbulence")]
    assert [row[0] for row in shown] == list(dict.fromkeys(stats.index.get_level_values(0)))
    for row in shown:
        for (launch, condition), cell in zip(cells, row[1:], strict=True):
            s = stats.loc[(row[0], launch, condition)]
            assert cell == f"{s.success_rate:.0%} · {s.range_pct_of_limit_mean:.1f}", (row[0], launch, condition)
