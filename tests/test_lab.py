"""railedu.lab builds the right `jupyter lab` command and finds the course notebooks."""
import os
import sys
from pathlib import Path

import pytest

from railedu import lab

REPO = Path(__file__).resolve().parents[1]


def test_checkout_notebooks_are_found():
    folder = lab.find_course_notebooks()
    assert folder == REPO / "notebooks"
    assert (folder / "01_beam_on_elastic_foundation.ipynb").exists()


@pytest.mark.parametrize("uid, wants_allow_root", [(0, True), (1000, False)])
def test_allow_root_only_as_root(monkeypatch, tmp_path, uid, wants_allow_root):
    monkeypatch.setattr(os, "geteuid", lambda: uid, raising=False)
    command = lab.lab_command(tmp_path, extra_args=("--no-browser",))
    assert command[:3] == [sys.executable, "-m", "jupyterlab"]
    assert f"--ServerApp.root_dir={tmp_path}" in command
    assert ("--allow-root" in command) is wants_allow_root
    assert command[-1] == "--no-browser"


def test_missing_folder_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="not a folder"):
        lab.launch_lab(notebook_dir=tmp_path / "nowhere")
