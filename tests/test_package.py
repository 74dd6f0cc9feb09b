"""The package's shape: the layer contract holds and catches an upward import; the top-level surface is lazy."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).parent / "lint-imports"


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run([str(LINT_IMPORTS), "--no-cache"], cwd=root, env=env, capture_output=True, text=True,
                          timeout=300)


def test_the_layers_hold_and_an_upward_import_breaks_them(tmp_path: Path) -> None:
    kept = lint_imports(REPO)
    assert kept.returncode == 0, kept.stdout
    assert "1 kept, 0 broken" in kept.stdout
    shutil.copytree(REPO / "glider_rl", tmp_path / "glider_rl", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "pyproject.toml", tmp_path)
    planted = tmp_path / "glider_rl" / "sim" / "envelope.py"
    planted.write_text(planted.read_text() + "\nfrom glider_rl.training.config import TrainConfig  # noqa: E402\n")
    broken = lint_imports(tmp_path)
    assert broken.returncode == 1
    assert "glider_rl.sim is not allowed to import glider_rl.training" in broken.stdout
    assert "glider_rl.sim.envelope -> glider_rl.training.config" in broken.stdout


def test_import_glider_rl_is_light_and_names_the_public_surface() -> None:
    code = ("import sys, glider_rl; heavy = [m for m in ('torch', 'jsbsim', 'casadi', 'control') if m in sys.modules]; "
            "print(heavy); print(glider_rl.GliderEnv.__module__, glider_rl.make_lqr.__module__, "
            "glider_rl.fly.__module__); glider_rl.no_such_name")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    out = done.stdout.splitlines()
    assert out[0] == "[]"  # nothing heavy until a name is used
    assert out[1] == "glider_rl.envs.glider_env glider_rl.controllers.lqr glider_rl.evaluation.rollout"
    assert "AttributeError: module 'glider_rl' has no attribute 'no_such_name'" in done.stderr
