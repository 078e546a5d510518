"""Each binding against the artifact its stage writes from the same input (bit for bit: the stages are
deterministic), the array forms users pass, and bad input raising the stages' messages."""
import os
import threading
import time

import h5py
import numpy as np
import pytest

import rfcorr
from conftest import DEMO, TREES, read, read_csr, stage, stage_error


@pytest.fixture(scope="module")
def wolf0():
    return rfcorr.read_mesh(os.path.join(DEMO, "wolf0.off"))


def test_read_mesh_is_the_spectrum_artifacts_mesh(wolves, wolf0):
    V, F = wolf0
    assert V.dtype == np.float64 and F.dtype == np.int32 and V.shape == (4344, 3) and F.shape == (8684, 3)
    spectrum = wolves["wolf0"][1]
    np.testing.assert_array_equal(F, read(spectrum, "mesh/faces"))
    with h5py.File(spectrum, "r") as f:
        s = f.attrs["scale"]
    np.testing.assert_allclose(V * s, read(spectrum, "mesh/vertices"), rtol=1e-12, atol=1e-15)
    Vu, Fu = rfcorr.read_mesh(spectrum)  # a spectrum artifact's mesh, as the stages read it
    np.testing.assert_array_equal(Vu, read(spectrum, "mesh/vertices"))
    np.testing.assert_array_equal(Fu, F)


def test_spectrum_bit_for_bit(wolves, wolf0):
    V, F = wolf0
    evals, evecs, mass = rfcorr.spectrum(V, F)
    spectrum = wolves["wolf0"][1]
    assert evecs.shape == (4344, rfcorr.defaults("spectrum")["num_eigenpairs"])
    np.testing.assert_array_equal(evals, read(spectrum, "eigenvalues"))
    np.testing.assert_array_equal(evecs, read(spectrum, "eigenvectors").astype(np.float64))
    np.testing.assert_array_equal(mass, read(spectrum, "mass"))
    # int64 faces and Fortran-ordered arrays are the same input.
    e2, v2, m2 = rfcorr.spectrum(np.asfortranarray(V), np.asfortranarray(F.astype(np.int64)))
    np.testing.assert_array_equal(e2, evals)
    np.testing.assert_array_equal(v2, evecs)
    # Fewer eigenpairs: k is spectrum.num_eigenpairs.
    e3, v3, _ = rfcorr.spectrum(V, F, k=20)
    assert e3.shape == (20,) and v3.shape == (4344, 20)


def test_float32_vertices_are_their_float64_values(wolf0):
    V, F = wolf0
    V32 = V.astype(np.float32)
    a = rfcorr.fps(V32, F, 30, return_radius=True)
    b = rfcorr.fps(V32.astype(np.float64), F, 30, return_radius=True)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_wks_bit_for_bit(wolves, wolf0):
    spectrum = wolves["wolf0"][1]
    V, F = wolf0
    evals, evecs, mass = read(spectrum, "eigenvalues"), read(spectrum, "eigenvectors"), read(spectrum, "mass")
    table = rfcorr.wks(evals, evecs, V=V, F=F, mass=mass)
    wks = wolves["wolf0"][2]
    np.testing.assert_array_equal(table.values, read(wks, "values"))
    # Without the mesh: the WKS rows alone, the same values.
    bare = rfcorr.wks(evals, evecs)
    assert bare.values.shape[0] < table.values.shape[0]
    np.testing.assert_array_equal(bare.values, table.values[: bare.values.shape[0]])
    np.testing.assert_array_equal(table.energies, read(wks, "energies"))
    np.testing.assert_array_equal(table.k_values, read(wks, "k_values"))
    # The Shape path (spectrum then WKS in memory) is the same table.
    shape = rfcorr.Shape.read(os.path.join(DEMO, "wolf0.off"))
    np.testing.assert_array_equal(shape.wks().values, read(wks, "values"))


def test_fps_bit_for_bit(tmp, wolf0):
    V, F = wolf0
    out = os.path.join(tmp, "wolf0.fps.h5")
    stage("fps", "--quiet", "--mesh", os.path.join(DEMO, "wolf0.off"), "--out", out, "--set", "fps.num_samples=40")
    samples, radius = rfcorr.fps(V, F, 40, return_radius=True)
    assert samples.dtype == np.int32
    np.testing.assert_array_equal(samples, read(out, "samples"))
    np.testing.assert_array_equal(radius, read(out, "radius"))


@pytest.mark.parametrize("method", ["heat", "exact"])
def test_geodesics_bit_for_bit(tmp, wolf0, method):
    V, F = wolf0
    sources = [0, 1000, 4343] if method == "heat" else [7]
    src = os.path.join(tmp, f"sources.{method}.txt")
    with open(src, "w") as f:
        f.write("\n".join(map(str, sources)) + "\n")
    out = os.path.join(tmp, f"wolf0.{method}.geodesics.h5")
    stage("geodesics", "--quiet", "--mesh", os.path.join(DEMO, "wolf0.off"), "--sources", src, "--out", out,
          "--set", f"geodesics.method={method}")
    D = rfcorr.geodesics(V, F, sources, method=method)
    assert D.shape == (len(sources), 4344) and D.dtype == np.float64
    np.testing.assert_array_equal(D.astype(np.float32), read(out, "distances"))
    assert np.all(D[np.arange(len(sources)), sources] == 0)


def test_forest_train_predict_save_load_against_the_stages(tmp, wolves, stage_forest):
    forest_file, pred_file = stage_forest
    shapes = [rfcorr.Shape.read(wolves[n][0]) for n in ["wolf0", "wolf1"]]
    forest = rfcorr.Forest.train(shapes, num_trees=TREES)
    assert forest.num_trees == TREES and forest.num_labels == 4344
    X = forest.predict(rfcorr.Shape.read(wolves["wolf2"][0]))
    expected = read_csr(pred_file)
    assert X.shape == expected.shape == (4344, 4344) and X.dtype == np.float32
    np.testing.assert_array_equal(X.indptr, expected.indptr)
    np.testing.assert_array_equal(X.indices, expected.indices)
    np.testing.assert_array_equal(X.data, expected.data)
    # Either side reads the other's artifact.
    mine = os.path.join(tmp, "python.forest.h5")
    forest.save(mine)
    pred2 = os.path.join(tmp, "wolf2.pred-python-forest.h5")
    stage("predict", "--quiet", "--forest", mine, "--wks", wolves["wolf2"][2], "--out", pred2)
    np.testing.assert_array_equal(read_csr(pred2).data, expected.data)
    loaded = rfcorr.Forest.load(forest_file)
    X2 = loaded.predict(rfcorr.WksTable.read(wolves["wolf2"][2]))
    np.testing.assert_array_equal(X2.data, expected.data)
    np.testing.assert_array_equal(X2.indices, expected.indices)


def test_labels_arrays_and_files(tmp, wolves):
    shapes = [rfcorr.Shape.read(wolves[n][0]) for n in ["wolf0", "wolf1"]]
    n = 4344
    labels = np.arange(n)
    labels[::2] = -1  # half of wolf1 left out
    path = os.path.join(tmp, "wolf1.labels.txt")
    np.savetxt(path, labels, fmt="%d")
    a = rfcorr.Forest.train(shapes, labels=[None, labels], num_trees=1)
    b = rfcorr.Forest.train(shapes, labels=[None, path], num_trees=1)
    np.testing.assert_array_equal(a.predict(shapes[1]).data, b.predict(shapes[1]).data)
    with pytest.raises(rfcorr.InputError, match="labelling has 10 entries for 4344 vertices"):
        rfcorr.Forest.train(shapes, labels=[None, labels[:10]], num_trees=1)


def test_bad_input_raises_the_stages_message(tmp, wolf0):
    V, F = wolf0
    bad = os.path.join(tmp, "bad.off")
    with open(bad, "w") as f:
        f.write("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
    message, code = stage_error("spectrum", "--mesh", bad, "--out", os.path.join(tmp, "bad.h5"))
    assert code == 2
    with pytest.raises(rfcorr.InputError) as e:
        rfcorr.read_mesh(bad)
    assert str(e.value) == message
    assert not os.path.exists(os.path.join(tmp, "bad.h5"))
    # The same option error as --set, after the origin.
    message, code = stage_error("spectrum", "--mesh", bad, "--out", os.path.join(tmp, "bad.h5"), "--set", "spectrum.bogus=1")
    assert code == 1
    with pytest.raises(rfcorr.UsageError) as e:
        rfcorr.spectrum(V, F, bogus=1)
    assert str(e.value).split(": ", 1)[1] == message.split(": ", 1)[1]
    with pytest.raises(rfcorr.UsageError, match="spectrum.tolerance: expected number"):
        rfcorr.spectrum(V, F, tolerance="small")
    # Arrays that are not a mesh.
    with pytest.raises(rfcorr.InputError, match="faces must be an integer array"):
        rfcorr.spectrum(V, F.astype(np.float64))
    with pytest.raises(rfcorr.InputError, match=r"expected an \(n, 3\) array of vertex positions, got shape \(4344, 2\)"):
        rfcorr.fps(V[:, :2], F, 5)
    F2 = F.astype(np.int64)
    F2[5, 1] = 2 ** 40
    with pytest.raises(rfcorr.InputError, match="face 5: vertex index 1099511627776 is out of range"):
        rfcorr.fps(V, F2, 5)
    F3 = F.copy()
    F3[2, 0] = 5000
    with pytest.raises(rfcorr.InputError, match="vertex index outside 0..4343"):
        rfcorr.spectrum(V, F3)
    with pytest.raises(rfcorr.InputError, match="sources: entry 1: vertex 9999 is outside 0..4343"):
        rfcorr.geodesics(V, F, [0, 9999])
    # A file of the wrong kind, as rfcorr-predict reports it.
    spectrum_file = os.path.join(tmp, "wolf0.spectrum.h5")
    message, code = stage_error("predict", "--forest", spectrum_file, "--wks", spectrum_file, "--out", os.path.join(tmp, "x.h5"))
    with pytest.raises(rfcorr.InputError) as e:
        rfcorr.Forest.load(spectrum_file)
    assert str(e.value) == message
    assert isinstance(e.value, rfcorr.Error) and isinstance(e.value, ValueError)


def test_long_calls_release_the_gil(wolf0):
    V, F = wolf0
    ticks = []
    done = threading.Event()

    def work():
        rfcorr.geodesics(V, F, list(range(0, 4344, 12)))  # ~360 heat sources
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.002)
    t.join()
    elapsed = time.perf_counter() - start
    # The main thread kept running: with the GIL held it would have ticked once or twice.
    assert elapsed > 0.05 and len(ticks) > 10, (elapsed, len(ticks))


def test_defaults_are_the_stages(tmp):
    """The options come from the stages' declarations: the defaults are configs/default.json's, and those
    rfcorr-match prints (one source of truth)."""
    import json
    from conftest import SOURCE
    config = json.load(open(os.path.join(SOURCE, "configs", "default.json")))
    printed = json.loads(stage("match", "--print-config").stdout)
    for section in ["spectrum", "wks", "train", "predict", "fps", "geodesics", "gtmatch", "fmap", "refine", "symmetry",
                    "labels", "eval"]:
        assert rfcorr.defaults(section) == config[section], section
        if section in printed:
            assert printed[section] == config[section], section
    assert sorted(printed) == ["fmap", "fps", "geodesics", "gtmatch", "labels", "predict", "refine", "spectrum",
                               "symmetry", "train", "wks"]


def test_arguments_are_checked_as_the_stages_check_them(wolves, wolf0):
    """The Python entry points run the option declarations and the spectrum artifact's checks: every bad
    argument is an rfcorr error naming the argument, never a cast error, a MemoryError or a silent result."""
    V, F = wolf0
    spectrum = wolves["wolf0"][1]
    evals, evecs, mass = read(spectrum, "eigenvalues"), read(spectrum, "eigenvectors").astype(np.float64), read(spectrum, "mass")
    # k is spectrum.num_eigenpairs, checked by its declaration (at least 2, an integer).
    for k in (1, 0, -3):
        with pytest.raises(rfcorr.UsageError, match="spectrum.num_eigenpairs"):
            rfcorr.spectrum(V, F, k=k)
    for k in (True, "abc", 20.5, float("nan"), 2 ** 40, 2 ** 100):
        with pytest.raises(rfcorr.UsageError, match="num_eigenpairs|k=") as e:
            rfcorr.spectrum(V, F, k=k)
        assert "Unable to cast" not in str(e.value)
    with pytest.raises(rfcorr.UsageError, match="fps.num_samples"):
        rfcorr.fps(V, F, "many")
    with pytest.raises(rfcorr.UsageError, match="geodesics.method"):
        rfcorr.geodesics(V, F, 0, method=3)
    with pytest.raises(rfcorr.InputError, match="sources: an empty list"):
        rfcorr.geodesics(V, F, [])
    with pytest.raises(rfcorr.InputError, match="out of range|outside"):
        rfcorr.geodesics(V, F, 2 ** 40)
    # rfcorr.wks: the checks of a spectrum artifact, naming the argument.
    bad = evals.copy()
    bad[3] = np.nan
    with pytest.raises(rfcorr.InputError, match="evals: non-finite"):
        rfcorr.wks(bad, evecs)
    with pytest.raises(rfcorr.InputError, match="evals: not in ascending order"):
        rfcorr.wks(evals[::-1].copy(), evecs)
    bad = evecs.copy()
    bad[10, 4] = np.inf
    with pytest.raises(rfcorr.InputError, match="evecs: non-finite"):
        rfcorr.wks(evals, bad)
    with pytest.raises(rfcorr.InputError, match="num_components: must be at least 1"):
        rfcorr.wks(evals, evecs, num_components=0)
    with pytest.raises(rfcorr.InputError, match="mass: entries must be positive"):
        rfcorr.wks(evals, evecs, mass=-mass)
    with pytest.raises(rfcorr.UsageError, match="V without F"):
        rfcorr.wks(evals, evecs, V=V)
    # The size limit holds without a mesh too: refused before anything is allocated.
    for n in (10 ** 6, 10 ** 7):
        with pytest.raises(rfcorr.Error, match="wks.num_energies"):
            rfcorr.wks(evals, evecs, num_energies=n)
    # What is accepted still gives the stage's table.
    assert rfcorr.wks(evals, evecs).values.shape[1] == 4344


def test_meshes_in_memory_reprs_and_section_keywords(tmp, wolves, wolf0):
    import subprocess
    import sys
    V, F = wolf0

    class Mesh:  # what trimesh.Trimesh offers
        vertices, faces = V.astype(np.float32), F.astype(np.int64)

    for given in [(V, F), [V, F], Mesh()]:
        V2, F2 = rfcorr.read_mesh(given)
        np.testing.assert_array_equal(F2, F)
        np.testing.assert_array_equal(V2, given[0] if isinstance(given, (tuple, list)) else Mesh.vertices)
    with pytest.raises(rfcorr.InputError, match=r"mesh: F: expected an \(m, 3\) array of triangles"):
        rfcorr.read_mesh((V, F[:, :2]))
    with pytest.raises(rfcorr.InputError, match="an object with .vertices and .faces"):
        rfcorr.read_mesh(42)
    # An object with .vertices and .faces is a shape wherever one is taken.
    assert rfcorr.Shape.read(wolves["wolf0"][0]).num_vertices == 4344
    forest = rfcorr.Forest.train([Mesh(), (V, F)], num_trees=1)
    text = repr(forest)
    assert text.startswith("<rfcorr.Forest: 1 trees, 4344 labels, ") and " features, trained on " in text
    # A section given as something else than a dict names the section and what it takes.
    with pytest.raises(rfcorr.UsageError, match=r"refine must be a dict of refine options, e.g. refine=\{"):
        rfcorr.match(Mesh(), (V, F), forest, refine=60)
    # Without numpy the import fails at once, saying so (a module named numpy that cannot be imported).
    fake = os.path.join(tmp, "no-numpy")
    os.makedirs(os.path.join(fake, "numpy"), exist_ok=True)
    open(os.path.join(fake, "numpy", "__init__.py"), "w").write("raise ImportError('no numpy here')\n")
    env = dict(os.environ, PYTHONPATH=fake + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-c", "import rfcorr"], capture_output=True, text=True, env=env)
    assert r.returncode != 0 and "ImportError: rfcorr needs numpy" in r.stderr
