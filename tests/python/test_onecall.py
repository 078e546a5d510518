"""The one-call path gives the pipeline's figures: tosca-quick's protocol run through rfcorr.match per class
(experiments/onecall/onecall.py) against the recorded tosca-quick table (tests/e2e/golden), within 0.1 points
within 0.05, plain and symmetric, for the forest, regularised and ZoomOut maps. Slow (the whole experiment):
only with RFCORR_SLOW_TESTS=1 and the shared TOSCA unpacked into the build folder."""
import os
import subprocess
import sys

import pytest

from conftest import BIN, SOURCE


def test_tosca_quick_through_rfcorr_match_is_the_pipelines(tmp):
    if os.environ.get("RFCORR_SLOW_TESTS", "0") in ("", "0"):
        pytest.skip("RFCORR-SKIP: the one-call tosca-quick runs only with RFCORR_SLOW_TESTS=1 (the whole experiment)")
    data = os.path.join(os.path.dirname(os.path.abspath(BIN)), "data", "tosca")
    if not os.path.exists(os.path.join(data, "cat0.off")):
        pytest.skip("RFCORR-SKIP: no TOSCA in the build folder (the shared datasets are absent)")
    out = os.path.join(tmp, "onecall")
    r = subprocess.run([sys.executable, os.path.join(SOURCE, "experiments", "onecall", "onecall.py"), "--pipeline",
                        os.path.join(SOURCE, "pipelines", "tosca-quick.json"), "--data", data, "--out", out,
                        "--compare", os.path.join(SOURCE, "tests", "e2e", "golden", "tosca-quick.table.csv"),
                        "--tolerance", "0.1"], capture_output=True, text=True)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    compared = [line for line in r.stdout.splitlines() if "difference" in line]
    assert len(compared) == 6, r.stdout  # forest, regularized, zoomout x plain, symmetric
