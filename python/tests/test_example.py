"""The example script runs and writes its figures."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT


def test_the_quickstart_example_runs(tmp_path):
    pytest.importorskip("matplotlib")
    script = ROOT / "examples" / "python_quickstart.py"
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert "paper_t2_circle" in p.stdout and "slack probability" in p.stdout
    for f in ["tensions.png", "tracking_error.png"]:
        assert (tmp_path / f).stat().st_size > 5000
