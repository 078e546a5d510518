"""`pip install .` into a fresh venv (offline), then the installed package and stages used from outside the
checkout: the same results as the build tree's module, the stages on PATH, the viewer's three.js found."""
import os
import subprocess
import sys

import numpy as np
import pytest

import rfcorr
from conftest import BIN, DEMO, SOURCE


@pytest.fixture(scope="module")
def venv(tmp):
    try:
        import ensurepip  # noqa: F401  (python3-venv: a venv with pip)
    except ImportError:
        pytest.skip("RFCORR-SKIP: this Python has no venv with pip (python3-venv)")
    path = os.path.join(tmp, "venv")
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", path], check=True)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PIP_CONFIG_FILE")}
    build = os.path.dirname(os.path.abspath(BIN))
    # The build folder of this test run (a no-op build when it is up to date); --no-index: nothing from the network.
    r = subprocess.run([os.path.join(path, "bin", "python"), "-m", "pip", "install", "--no-index", "--quiet",
                        "--config-settings", "build-dir=" + build, SOURCE],
                       capture_output=True, text=True, env=env, cwd=tmp)
    assert r.returncode == 0, r.stdout + r.stderr
    return path, env


def run_outside(venv, code, tmp):
    path, env = venv
    outside = os.path.join(tmp, "elsewhere")
    os.makedirs(outside, exist_ok=True)
    env = dict(env, PATH=os.path.join(path, "bin") + os.pathsep + env.get("PATH", ""))
    env.pop("RFCORR_THREE_JS", None)
    return subprocess.run([os.path.join(path, "bin", "python"), "-c", code], capture_output=True, text=True, env=env,
                          cwd=outside)


def test_the_installed_module_gives_the_build_trees_results(venv, tmp):
    mesh = os.path.join(DEMO, "wolf0.off")
    out = os.path.join(tmp, "evals.npy")
    r = run_outside(venv, "import numpy, rfcorr; V, F = rfcorr.read_mesh(%r); "
                          "evals, evecs, mass = rfcorr.spectrum(V, F, k=20); numpy.save(%r, evals); "
                          "print(rfcorr.__file__)" % (mesh, out), tmp)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().startswith(venv[0]), "imported " + r.stdout + ", not the venv's package"
    V, F = rfcorr.read_mesh(mesh)
    np.testing.assert_array_equal(np.load(out), rfcorr.spectrum(V, F, k=20)[0])


def test_the_stages_are_on_path_and_find_three_js(venv, tmp):
    path, _ = venv
    for stage in os.listdir(BIN):
        if stage.startswith("rfcorr-"):
            assert os.access(os.path.join(path, "bin", stage), os.X_OK), stage + " is not installed"
    r = run_outside(venv, "import shutil, subprocess; s = shutil.which('rfcorr-spectrum'); print(s); "
                          "subprocess.run([s, '--help'], check=True, capture_output=True)", tmp)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == os.path.join(path, "bin", "rfcorr-spectrum")
    build_three = os.path.join(os.path.dirname(os.path.abspath(BIN)), "share", "rfcorr", "three.cjs")
    if not os.path.exists(build_three):
        pytest.skip("this build has no three.js (scripts/install-deps.sh fetches it from npm)")
    three = open(build_three, "rb").read()
    assert open(os.path.join(path, "share", "rfcorr", "three.cjs"), "rb").read() == three
    page = os.path.join(tmp, "viewer.html")
    mesh = os.path.join(DEMO, "wolf0.off")
    r = run_outside(venv, "import numpy, rfcorr; s = rfcorr.Shape.read(%r); "
                          "rfcorr.write_viewer(%r, s, s, numpy.arange(s.num_vertices))" % (mesh, page), tmp)
    assert r.returncode == 0, r.stderr
    assert three[:2000].decode() in open(page, encoding="utf-8").read()
