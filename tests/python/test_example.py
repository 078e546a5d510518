"""The worked example of the README (examples/match_demo.py) runs as a user runs it, and what it writes agrees
with the library: its saved map is the one rfcorr.match gives, its forest reads back, its page holds the map."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import rfcorr
from conftest import DEMO, SOURCE


def test_the_worked_example_runs_and_writes_what_the_library_computes(tmp_path):
    run = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "match_demo.py"), str(tmp_path)],
                         capture_output=True, text=True, env=dict(os.environ), timeout=250)
    if run.returncode != 0 and "has no three.js" in run.stderr:
        pytest.skip("RFCORR-SKIP: this build has no three.js (the example ends with a viewer page)")
    assert run.returncode == 0, run.stderr
    T = np.loadtxt(tmp_path / "wolf2.map.txt", dtype=np.int64)
    wolf0, wolf2 = (rfcorr.Shape.read(os.path.join(DEMO, f"wolf{i}.off")) for i in (0, 2))
    n0, n2 = (rfcorr.read_mesh(os.path.join(DEMO, f"wolf{i}.off"))[0].shape[0] for i in (0, 2))
    assert T.shape == (n2,)
    assert T.min() >= 0 and T.max() < n0
    # The saved forest is the one the example matched with: the same map again from it (deterministic).
    forest = rfcorr.Forest.load(str(tmp_path / "wolves.forest.h5"))
    np.testing.assert_array_equal(rfcorr.match(wolf2, wolf0, forest, method="regularized"), T)
    # The figure it prints is the evaluation of that map (the identity is the truth of the demo wolves).
    printed = float(re.search(r"regularized\s+mean error [0-9.]+, within 0.05: ([0-9.]+)%", run.stdout).group(1))
    e = rfcorr.evaluate(T, wolf0, num_samples=500)
    assert printed == pytest.approx(100 * e["within_005"], abs=0.05)
    page = (tmp_path / "wolf2.html").read_text()
    assert "wolf2 -&gt; wolf0" in page or "wolf2 -> wolf0" in page
