"""Run folders: what --out may name, what --force may clear, and JSON errors that name their file."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from glider_rl.common.records import OutputDirectoryError, RunDirectory, read_json


@pytest.mark.parametrize("name", ["", ".", "..", "/", "~", "HOME"])
def test_out_may_not_be_the_current_directory_an_ancestor_root_or_home(tmp_path, monkeypatch, name) -> None:
    here = tmp_path / "work" / "here"
    here.mkdir(parents=True)
    (here / "keep.txt").write_text("x")
    monkeypatch.chdir(here)
    folder = RunDirectory(Path.home() if name == "HOME" else Path(name).expanduser())
    with pytest.raises(OutputDirectoryError, match=r"^--out .*(empty|current directory|/ directory|home directory)"):
        folder.prepare(force=True)
    assert (here / "keep.txt").read_text() == "x"


def test_force_clears_a_runs_own_folder_only(tmp_path) -> None:
    users = tmp_path / "users"
    (users / "d").mkdir(parents=True)
    (users / "keep.txt").write_text("mine")
    with pytest.raises(OutputDirectoryError, match="holds files that no glider-rl run wrote"):
        RunDirectory(users).prepare(force=True)
    assert (users / "keep.txt").read_text() == "mine" and (users / "d").is_dir() and not (users / ".lock").exists()

    run = tmp_path / "run"
    first = RunDirectory(run)
    first.prepare()
    (run / "summary.csv").write_text("old")
    first.release()
    again = RunDirectory(run)
    again.prepare(force=True)
    again.release()
    assert sorted(p.name for p in run.iterdir()) == [".lock"]


def test_a_dangling_symlink_is_named_as_one(tmp_path) -> None:
    link = tmp_path / "out"
    os.symlink(tmp_path / "gone", link)
    with pytest.raises(OutputDirectoryError, match=r"is a dangling symbolic link \(to .*gone\)"):
        RunDirectory(link).prepare()


def test_read_json_names_the_file_and_the_place(tmp_path) -> None:
    bad = tmp_path / "c.json"
    bad.write_text('{"steps": 3,\n "seed": }')
    with pytest.raises(ValueError, match=r"^--config .*c\.json is not valid JSON \(Expecting value at line 2, "
                                         r"column 10\)"):
        read_json(bad, "--config")
