"""rfcorr-match on the demo wolves end to end, against the chain of stages the pipelines run (bit for bit, with
the reference's symmetry map as the plans pass it to rfcorr-fmap and rfcorr-refine), its cache, matching without
a reference against the pair stages, the side decision on a forest whose labels are mirrored, and the Python
match() and evaluate() against the same."""
import os
import time

import numpy as np
import pytest

import rfcorr
from conftest import TREES, read, stage, stage_error


@pytest.fixture(scope="module")
def syms(tmp, wolves):
    """rfcorr-symmetry on the spectra of wolf0 and wolf1, as the plans compute a shape's own symmetry map."""
    out = {}
    for name in ["wolf0", "wolf1"]:
        out[name] = os.path.join(tmp, name + ".sym.h5")
        stage("symmetry", "--quiet", "--mesh", wolves[name][1], "--out", out[name])
    return out


def stage_chain(tmp, wolves, pred, stem, sym=None):
    """The pipeline's stages for wolf2 -> wolf0: fps, gtmatch, fmap, refine (plan.mk's rules), with --sym."""
    M, R = wolves["wolf2"][1], wolves["wolf0"][1]
    fps, matches, fmap, refined = (os.path.join(tmp, stem + "." + k + ".h5") for k in ["fps", "matches", "fmap", "zoomout"])
    with_sym = ["--sym", sym] if sym else []
    stage("fps", "--quiet", "--mesh", M, "--out", fps)
    common = ["--test", M, "--reference", R, "--prediction", pred]
    stage("gtmatch", "--quiet", *common, "--samples", fps, "--out", matches)
    stage("fmap", "--quiet", *common, "--matches", matches, "--out", fmap, *with_sym)
    stage("refine", "--quiet", "--test", M, "--reference", R, "--map", fmap, "--out", refined, *with_sym)
    return {"fps": fps, "matches": matches, "fmap": fmap, "zoomout": refined}


@pytest.fixture(scope="module")
def chain(tmp, wolves, stage_forest, syms):
    return stage_chain(tmp, wolves, stage_forest[1], "wolf2", syms["wolf0"])


@pytest.fixture(scope="module")
def mirrored(tmp, wolves, syms):
    """A forest on wolf1 whose labels are mirrored (vertex v carries the label of its mirror vertex, from wolf0's
    symmetry map: the wolves share their vertex order), so that wolf2's map to wolf0 comes out mirrored unless
    the side is decided; the stage chain with and without --sym."""
    sym = read(syms["wolf0"], "symmetry")
    labels = os.path.join(tmp, "mirrored.labels.txt")
    np.savetxt(labels, sym, fmt="%d")
    forest, pred = os.path.join(tmp, "mirrored.forest.h5"), os.path.join(tmp, "mirrored.pred.h5")
    stage("train", "--quiet", "--wks", wolves["wolf1"][2], "--labels", labels, "--out", forest,
          "--set", f"train.num_trees={TREES}")
    stage("predict", "--quiet", "--forest", forest, "--wks", wolves["wolf2"][2], "--out", pred)
    return {"sym": sym, "labels": labels, "decided": stage_chain(tmp, wolves, pred, "mirrored", syms["wolf0"]),
            "plain": stage_chain(tmp, wolves, pred, "mirrored.plain")}


def sides(T, sym):
    """The fractions of vertices mapped exactly to their true image and to its mirror: wolf2 and wolf0 share
    their vertex order, so the true map is the identity and its mirror is sym."""
    return np.mean(T == np.arange(len(sym))), np.mean(T == sym)


def assert_unmirrored(T, sym):
    right, mirror = sides(T, sym)
    assert right > 0.05 and mirror < right / 5, (right, mirror)


def assert_mirrored(T, sym):
    right, mirror = sides(T, sym)
    assert mirror > 0.05 and right < mirror / 5, (right, mirror)


@pytest.fixture(scope="module")
def free_chain(tmp, wolves, stage_forest, chain, syms):
    """The stages of a pair without a reference (the vlasic plan's rules), wolf2 -> wolf1: both predicted,
    gtmatch and fmap with --reference-prediction, refine between the two."""
    forest, pred = stage_forest
    M, N = wolves["wolf2"][1], wolves["wolf1"][1]
    pred_N = os.path.join(tmp, "wolf1.pred.h5")
    stage("predict", "--quiet", "--forest", forest, "--wks", wolves["wolf1"][2], "--out", pred_N)
    matches, fmap, refined = (os.path.join(tmp, "wolf2~wolf1." + k + ".h5") for k in ["matches", "fmap", "zoomout"])
    common = ["--test", M, "--reference", N, "--prediction", pred, "--reference-prediction", pred_N]
    stage("gtmatch", "--quiet", *common, "--samples", chain["fps"], "--out", matches)
    stage("fmap", "--quiet", *common, "--matches", matches, "--out", fmap, "--sym", syms["wolf1"])
    stage("refine", "--quiet", "--test", M, "--reference", N, "--map", fmap, "--out", refined, "--sym", syms["wolf1"])
    return {"fps": chain["fps"], "matches": matches, "fmap": fmap, "zoomout": refined}


@pytest.fixture(scope="module")
def py_forest(wolves):
    """rfcorr.Forest.train on wolf0 and wolf1 (the stage_forest's trees) and the three wolves as Shapes."""
    shapes = {n: rfcorr.Shape.read(wolves[n][0]) for n in wolves}
    return rfcorr.Forest.train([shapes["wolf0"], shapes["wolf1"]], num_trees=TREES), shapes


def run_match(tmp, wolves, method, work, out, *extra, reference="wolf0"):
    return stage("match", "--train", wolves["wolf0"][0], wolves["wolf1"][0], "--reference", wolves[reference][0],
                 "--test", wolves["wolf2"][0], "--work", work, "--out", out, "--method", method,
                 "--set", f"train.num_trees={TREES}", *extra)


def test_rfcorr_match_end_to_end_and_cached(tmp, wolves, chain, syms):
    work, out = os.path.join(tmp, "work"), os.path.join(tmp, "maps")
    first = run_match(tmp, wolves, "zoomout", work, out)
    assert "trees: 1/3" in first.stderr and "left" in first.stderr  # progress with time left
    assert "regularisation:" in first.stderr and "about" in first.stderr
    text = np.loadtxt(os.path.join(out, "wolf2.map.txt"), dtype=np.int64)
    h5 = read(os.path.join(out, "wolf2.map.h5"), "map")
    assert text.shape == (4344,) and np.array_equal(text, h5)
    # The same maps as the chain of stages.
    np.testing.assert_array_equal(read(os.path.join(out, "wolf2.map.h5"), "map_regularized"), read(chain["fmap"], "map"))
    np.testing.assert_array_equal(read(os.path.join(out, "wolf2.map.h5"), "map_forest"), read(chain["fmap"], "map_forest"))
    np.testing.assert_array_equal(h5, read(chain["zoomout"], "map"))
    # The reference's symmetry map, computed in the work folder, is rfcorr-symmetry's on its spectrum.
    sym_files = [f for f in os.listdir(work) if f.endswith(".sym.h5")]
    assert len(sym_files) == 1 and sym_files[0].startswith("wolf0.")
    np.testing.assert_array_equal(read(os.path.join(work, sym_files[0]), "symmetry"), read(syms["wolf0"], "symmetry"))
    import h5py
    with h5py.File(os.path.join(out, "wolf2.map.h5"), "r") as f:
        assert f.attrs["side_decided"] == 1 and f.attrs["symmetry"] == os.path.join(work, sym_files[0])
    # A second call reuses the forest, the spectra and the symmetry map: nothing new in the work folder, same map.
    files = sorted(os.listdir(work))
    assert len([f for f in files if f.startswith("forest.")]) == 1
    assert len(files) == 8  # 3 x (spectrum, wks), the forest, the reference's symmetry map
    second = run_match(tmp, wolves, "zoomout", work, out)
    assert "reusing the forest" in second.stderr and "trees:" not in second.stderr
    # The forest, two training shapes, the reference, its symmetry map and the test.
    assert second.stderr.count("reusing") == 6
    assert sorted(os.listdir(work)) == files
    np.testing.assert_array_equal(read(os.path.join(out, "wolf2.map.h5"), "map"), h5)
    # --quiet: nothing on stderr. A changed option makes a new forest beside the old one.
    quiet = run_match(tmp, wolves, "forest", work, out, "--quiet", "--set", "train.seed=2")
    assert quiet.stderr == ""
    assert len([f for f in os.listdir(work) if f.startswith("forest.")]) == 2


def test_rfcorr_match_without_a_reference_is_the_pair_stages(tmp, wolves, free_chain):
    work, out = os.path.join(tmp, "work"), os.path.join(tmp, "free")
    run_match(tmp, wolves, "zoomout", work, out, "--reference-free", "--quiet", reference="wolf1")
    h5 = os.path.join(out, "wolf2.map.h5")
    np.testing.assert_array_equal(read(h5, "map_forest"), read(free_chain["fmap"], "map_forest"))
    np.testing.assert_array_equal(read(h5, "map_regularized"), read(free_chain["fmap"], "map"))
    np.testing.assert_array_equal(read(h5, "C"), read(free_chain["fmap"], "C"))
    np.testing.assert_array_equal(read(h5, "map"), read(free_chain["zoomout"], "map"))
    np.testing.assert_array_equal(np.loadtxt(os.path.join(out, "wolf2.map.txt"), dtype=np.int64), read(h5, "map"))
    assert read(h5, "map").max() < 4344  # wolf1's vertices
    import h5py
    with h5py.File(h5, "r") as f:
        assert f.attrs["reference_free"] == 1
    message, code = stage_error("match", "--train", wolves["wolf0"][0], "--reference", wolves["wolf1"][0],
                                "--reference-free", "--reference-labels", os.path.join(tmp, "none.txt"),
                                "--test", wolves["wolf2"][0], "--work", work, "--out", out)
    assert code == 1 and "--reference-labels with --reference-free" in message


def test_rfcorr_match_names_tests_with_one_stem_by_their_folders(tmp, wolves):
    import shutil
    work, out = os.path.join(tmp, "work"), os.path.join(tmp, "stems")
    copies = []
    for folder in ["a", "b"]:
        os.makedirs(os.path.join(tmp, "scans", folder), exist_ok=True)
        copies.append(shutil.copy(wolves["wolf2"][0], os.path.join(tmp, "scans", folder, "wolf2.off")))
    stage("match", "--quiet", "--train", wolves["wolf0"][0], wolves["wolf1"][0], "--reference", wolves["wolf0"][0],
          "--test", *copies, wolves["wolf1"][0], "--work", work, "--out", out, "--method", "forest",
          "--set", f"train.num_trees={TREES}")
    a, b = (np.loadtxt(os.path.join(out, f, "wolf2.map.txt"), dtype=np.int64) for f in ["a", "b"])
    assert a.shape == (4344,) and np.array_equal(a, b)  # the same mesh: the same map, in two files
    assert os.path.exists(os.path.join(out, "wolf1.map.h5")) and not os.path.exists(os.path.join(out, "wolf2.map.txt"))
    # One mesh twice has no second name: refused before any work, naming both.
    message, code = stage_error("match", "--train", wolves["wolf0"][0], "--reference", wolves["wolf0"][0],
                                "--test", copies[0], os.path.join(tmp, "scans", "b", "..", "a", "wolf2.off"),
                                "--work", work, "--out", os.path.join(tmp, "twice"))
    assert code == 1 and f"--test names one mesh twice: {copies[0]} and " in message
    assert not os.path.exists(os.path.join(tmp, "twice"))


def test_rfcorr_match_bad_input(tmp, wolves):
    message, code = stage_error("match", "--train", wolves["wolf0"][0], "--labels", "identity", "identity",
                                "--reference", wolves["wolf0"][0], "--test", wolves["wolf2"][0],
                                "--work", os.path.join(tmp, "w2"), "--out", os.path.join(tmp, "o2"))
    assert code == 1 and "--labels names 2 labellings for 1 --train meshes" in message
    message, code = stage_error("match", "--train", wolves["wolf0"][0], "--reference", wolves["wolf0"][0],
                                "--test", wolves["wolf2"][0], "--work", os.path.join(tmp, "w2"),
                                "--out", os.path.join(tmp, "o2"), "--method", "best")
    assert code == 1 and "expected forest, regularized or zoomout" in message


def test_python_match_is_rfcorr_match(tmp, wolves, chain, py_forest):
    forest, shapes = py_forest
    d = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, method="zoomout", return_details=True)
    assert d["map"].dtype == np.int32 and d["map"].shape == (4344,)
    np.testing.assert_array_equal(d["map_regularized"], read(chain["fmap"], "map"))
    np.testing.assert_array_equal(d["map_zoomout"], read(chain["zoomout"], "map"))
    np.testing.assert_array_equal(d["samples"], read(chain["fps"], "samples"))
    np.testing.assert_array_equal(d["matches"]["p"], read(chain["matches"], "p"))
    np.testing.assert_array_equal(d["C"], read(chain["fmap"], "C"))
    assert isinstance(d, dict) and d.method == "zoomout"
    assert repr(d) == (f"<rfcorr.MatchResult: zoomout map of 4344 test vertices, {len(d['samples'])} samples, "
                       f"{len(d['matches']['p'])} matches, confidence {d['confidence']['value']:.2f}, "
                       + ("side decided>" if d["side_decided"] else "side not decided>"))
    # (V, F) pairs and paths are the same shapes.
    T = rfcorr.match(rfcorr.read_mesh(wolves["wolf2"][0]), wolves["wolf0"][0], forest)
    np.testing.assert_array_equal(T, d["map_regularized"])
    with pytest.raises(rfcorr.UsageError, match="unknown key 'refine.k_stop'"):
        rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, refine={"k_stop": 10})
    with pytest.raises(rfcorr.InputError, match="the labelling has 10 entries for 4344 vertices"):
        rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, reference_labels=np.arange(10))


def test_python_match_with_the_orientation_term_is_rfcorr_fmap(tmp, wolves, stage_forest, chain, py_forest):
    # fmap.orientation_weight > 0 needs both meshes in the regularisation, as rfcorr-fmap passes them.
    forest, shapes = py_forest
    fmap = os.path.join(tmp, "wolf2.oriented.fmap.h5")
    stage("fmap", "--quiet", "--test", wolves["wolf2"][1], "--reference", wolves["wolf0"][1], "--prediction",
          stage_forest[1], "--matches", chain["matches"], "--set", "fmap.orientation_weight=0.5", "--out", fmap)
    d = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, fmap={"orientation_weight": 0.5}, return_details=True)
    np.testing.assert_array_equal(d["C"], read(fmap, "C"))
    np.testing.assert_array_equal(d["map"], read(fmap, "map"))
    assert not np.array_equal(d["C"], read(chain["fmap"], "C"))  # the term changed the map


def test_python_match_without_a_reference_is_the_pair_stages(tmp, wolves, free_chain, py_forest):
    forest, shapes = py_forest
    d = rfcorr.match(shapes["wolf2"], shapes["wolf1"], forest, method="zoomout", reference_free=True,
                     return_details=True)
    np.testing.assert_array_equal(d["map_forest"], read(free_chain["fmap"], "map_forest"))
    np.testing.assert_array_equal(d["matches"]["p"], read(free_chain["matches"], "p"))
    np.testing.assert_array_equal(d["matches"]["q"], read(free_chain["matches"], "q"))
    np.testing.assert_array_equal(d["C_pred"], read(free_chain["fmap"], "C_pred"))
    np.testing.assert_array_equal(d["map_regularized"], read(free_chain["fmap"], "map"))
    np.testing.assert_array_equal(d["map_zoomout"], read(free_chain["zoomout"], "map"))
    with pytest.raises(rfcorr.UsageError, match="reference_labels with reference_free=True"):
        rfcorr.match(shapes["wolf2"], shapes["wolf1"], forest, reference_free=True, reference_labels=np.arange(4344))


def test_python_evaluate_is_rfcorr_eval(tmp, wolves, chain):
    out = os.path.join(tmp, "wolf2.eval.h5")
    stage("eval", "--quiet", "--map", chain["fmap"], "--target", wolves["wolf0"][1], "--out", out,
          "--set", "eval.num_samples=150", "--set", "eval.method=heat")
    r = rfcorr.evaluate(read(chain["fmap"], "map"), wolves["wolf0"][1], num_samples=150, method="heat")
    import h5py
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(r["vertices"], f["vertices"][()])
        np.testing.assert_array_equal(r["errors"], f["error"][()])
    assert r["count"] == 150 and 0 <= r["within_005"] <= 1


def test_plot_curves_draws_the_cumulative_errors(tmp, wolves, chain):
    matplotlib = pytest.importorskip("matplotlib", reason="no matplotlib for this Python (python3-matplotlib)")
    matplotlib.use("Agg")
    forest_map, final = read(chain["fmap"], "map_forest"), read(chain["fmap"], "map")
    results = {m: rfcorr.evaluate(x, wolves["wolf0"][1], num_samples=150, method="heat")
               for m, x in [("forest", forest_map), ("regularised", final)]}
    ax = rfcorr.plot_curves(results, max_error=0.2)
    lines = ax.get_lines()
    assert [l.get_label() for l in lines] == ["forest", "regularised"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["forest", "regularised"]
    for line, r in zip(lines, results.values()):
        x, y = line.get_xdata(), line.get_ydata()
        assert x[0] == 0 and x[-1] == pytest.approx(0.2)
        brute = [100.0 * np.mean(r["errors"] <= t) for t in x]
        np.testing.assert_allclose(y, brute)
    path = os.path.join(tmp, "curves.png")
    ax.figure.savefig(path)
    assert open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="no errors_symmetric"):
        rfcorr.plot_curves(results["forest"], symmetric=True)
    with pytest.raises(ValueError, match="1 labels for 2 results"):
        rfcorr.plot_curves(list(results.values()), labels=["one"])


def test_rfcorr_match_decides_the_side_as_the_stages_with_sym(tmp, wolves, mirrored, syms):
    import h5py
    work = os.path.join(tmp, "work")
    common = ["--train", wolves["wolf1"][0], "--labels", mirrored["labels"], "--reference", wolves["wolf0"][0],
              "--test", wolves["wolf2"][0], "--work", work, "--set", f"train.num_trees={TREES}"]
    out = os.path.join(tmp, "side")
    r = stage("match", *common, "--out", out, "--method", "zoomout")
    assert "(mirrored whole)" in r.stderr
    h5 = os.path.join(out, "wolf2.map.h5")
    np.testing.assert_array_equal(read(h5, "map_forest"), read(mirrored["decided"]["fmap"], "map_forest"))
    np.testing.assert_array_equal(read(h5, "map_regularized"), read(mirrored["decided"]["fmap"], "map"))
    np.testing.assert_array_equal(read(h5, "map"), read(mirrored["decided"]["zoomout"], "map"))
    right, mirror = sides(read(h5, "map_forest"), mirrored["sym"])
    assert mirror > right  # the forest's labels are mirrored...
    assert_unmirrored(read(h5, "map_regularized"), mirrored["sym"])  # ...the decided maps are not
    assert_unmirrored(read(h5, "map"), mirrored["sym"])
    with h5py.File(h5, "r") as f:
        assert f.attrs["side_decided"] == 1 and f.attrs["orientation_before"] < 0 < f.attrs["orientation_after"]
        assert f.attrs["orientation_mirrored_whole"] == 1
    # --sym none: the stages without --sym, a mirrored map, recorded as undecided.
    plain = os.path.join(tmp, "side-none")
    stage("match", *common, "--out", plain, "--method", "zoomout", "--sym", "none", "--quiet")
    h5 = os.path.join(plain, "wolf2.map.h5")
    np.testing.assert_array_equal(read(h5, "map_regularized"), read(mirrored["plain"]["fmap"], "map"))
    np.testing.assert_array_equal(read(h5, "map"), read(mirrored["plain"]["zoomout"], "map"))
    assert_mirrored(read(h5, "map"), mirrored["sym"])
    with h5py.File(h5, "r") as f:
        assert f.attrs["side_decided"] == 0 and f.attrs["symmetry"] == "none"
    # A given map, an artifact or text (0-based, as rfcorr-fmap --sym reads it): the same decision.
    for given in [syms["wolf0"], mirrored["labels"]]:
        o = os.path.join(tmp, "side-given")
        stage("match", *common, "--out", o, "--method", "zoomout", "--sym", given, "--quiet")
        np.testing.assert_array_equal(read(os.path.join(o, "wolf2.map.h5"), "map"), read(mirrored["decided"]["zoomout"], "map"))
    # A symmetry map above the quality limit is not used, with a warning naming it: the map stays mirrored.
    o = os.path.join(tmp, "side-untrusted")
    r = stage("match", *common, "--out", o, "--method", "regularized", "--set", "fmap.orientation_max_residual=1e-5")
    assert "this symmetry map is not used, and no side is decided" in r.stderr and ".sym.h5" in r.stderr
    np.testing.assert_array_equal(read(os.path.join(o, "wolf2.map.h5"), "map"), read(mirrored["plain"]["fmap"], "map"))
    with h5py.File(os.path.join(o, "wolf2.map.h5"), "r") as f:
        assert f.attrs["side_decided"] == 0
    # A map of another shape's size is refused, naming the file.
    short = os.path.join(tmp, "short.sym.txt")
    np.savetxt(short, np.arange(10), fmt="%d")
    message, code = stage_error("match", *common, "--out", o, "--sym", short)
    assert short in message and "10" in message
    assert "--sym" in stage("match", "--help").stdout


def test_python_match_decides_the_side_as_the_stages_with_sym(tmp, wolves, mirrored, syms):
    shapes = {n: rfcorr.Shape.read(wolves[n][0]) for n in wolves}
    forest = rfcorr.Forest.train([shapes["wolf1"]], labels=[mirrored["sym"]], num_trees=TREES)
    d = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, method="zoomout", return_details=True)
    assert d["side_decided"]
    np.testing.assert_array_equal(d["sym"], read(syms["wolf0"], "symmetry"))  # the map it decided with, as rfcorr-symmetry's
    np.testing.assert_array_equal(d["map_regularized"], read(mirrored["decided"]["fmap"], "map"))
    np.testing.assert_array_equal(d["map_zoomout"], read(mirrored["decided"]["zoomout"], "map"))
    assert_unmirrored(d["map"], mirrored["sym"])
    # The same with the map given as an array, an artifact or "auto"; sym=False is the stages without --sym.
    for given in [mirrored["sym"], syms["wolf0"], "auto"]:
        T = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, method="zoomout", sym=given)
        np.testing.assert_array_equal(T, d["map"])
    with pytest.warns(UserWarning, match="probably wrong"):
        p = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, method="zoomout", sym=False, return_details=True)
    assert not p["side_decided"]
    np.testing.assert_array_equal(p["map_regularized"], read(mirrored["plain"]["fmap"], "map"))
    np.testing.assert_array_equal(p["map_zoomout"], read(mirrored["plain"]["zoomout"], "map"))
    assert_mirrored(p["map"], mirrored["sym"])
    # Above the quality limit: a warning, and no decision.
    with pytest.warns(UserWarning, match="this symmetry map is not used"):
        T = rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, fmap={"orientation_max_residual": 1e-5})
    np.testing.assert_array_equal(T, read(mirrored["plain"]["fmap"], "map"))
    with pytest.raises(rfcorr.InputError, match="sym: has 10 entries, but the reference has 4344 vertices"):
        rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, sym=np.arange(10))
    with pytest.raises(rfcorr.InputError, match="entry 0: 4344 is not a vertex of the reference"):
        rfcorr.match(shapes["wolf2"], shapes["wolf0"], forest, sym=np.full(4344, 4344))


def test_rfcorr_match_checks_every_path_before_any_work(tmp, wolves):
    work, out = os.path.join(tmp, "w-early"), os.path.join(tmp, "o-early")
    good = ["--train", wolves["wolf0"][0], wolves["wolf1"][0], "--reference", wolves["wolf0"][0]]
    typo = os.path.join(tmp, "wolf9.off")
    cases = [
        (["--test", wolves["wolf2"][0], typo], f"{typo}: no such file (--test)"),  # the last --test
        (["--train", typo, "--test", wolves["wolf2"][0]], f"{typo}: no such file (--train)"),
        (["--test", wolves["wolf2"][0], "--labels", "identity", typo], f"{typo}: no such file (--labels)"),
        (["--test", wolves["wolf2"][0], "--sym", typo], f"{typo}: no such file (--sym)"),
        (["--test", wolves["wolf2"][0], "--reference-labels", typo], f"{typo}: no such file (--reference-labels)"),
        (["--test", wolves["wolf2"][0], "--sym", tmp], f"{tmp}: is a folder, not a file (--sym)"),
    ]
    for extra, expected in cases:
        args = list(good)
        if extra[0] == "--train":  # replaces the second training mesh
            args = ["--train", wolves["wolf0"][0], extra[1], "--reference", wolves["wolf0"][0]] + extra[2:]
        else:
            args += extra
        message, code = stage_error("match", *args, "--work", work, "--out", out)
        assert expected in message, (extra, message)
        assert not os.path.exists(work) and not os.path.exists(out)  # nothing computed, nothing made
    # The folders the call writes: a file where a folder is needed is refused before any work.
    blocker = os.path.join(tmp, "a-file")
    open(blocker, "w").write("x")
    message, _ = stage_error("match", *good, "--test", wolves["wolf2"][0], "--work", os.path.join(blocker, "w"),
                             "--out", out)
    assert "is not a folder (--work)" in message and not os.path.exists(out)


def test_python_checks_files_before_any_work_and_names_the_keyword(tmp, wolves, py_forest):
    forest, shapes = py_forest
    fresh = rfcorr.Shape.read(wolves["wolf2"][0])
    missing = os.path.join(tmp, "missing.h5")
    with pytest.raises(rfcorr.IoError, match=r"missing.h5: no such file \(rfcorr.match\(sym=...\)\)"):
        rfcorr.match(fresh, shapes["wolf0"], forest, sym=missing)
    with pytest.raises(rfcorr.IoError, match=r"no such file \(rfcorr.match\(reference_labels=...\)\)"):
        rfcorr.match(fresh, shapes["wolf0"], forest, reference_labels=missing)
    with pytest.raises(rfcorr.IoError, match=r"no such file \(rfcorr.Forest.train\(labels\[1\]=...\)\)"):
        rfcorr.Forest.train([fresh, rfcorr.Shape.read(wolves["wolf1"][0])], labels=[None, missing])


def test_rfcorr_eval_refuses_a_target_the_maps_do_not_go_to(tmp, wolves, chain):
    from conftest import DEMO
    out = os.path.join(tmp, "target.eval.h5")
    common = ["--set", "eval.num_samples=50", "--set", "eval.method=heat", "--out", out]
    # The reference as its mesh file (another scale than the spectrum artifact's unit area): accepted, and the
    # figures on stdout even with --quiet.
    for target in [wolves["wolf0"][1], wolves["wolf0"][0]]:
        r = stage("eval", "--quiet", "--map", chain["fmap"], "--target", target, *common)
        assert r.stderr == "" and "wolf2.fmap: plain: mean " in r.stdout and "within 0.05: " in r.stdout
    # The test shape: the same connectivity in another pose.
    message, code = stage_error("eval", "--map", chain["fmap"], "--target", wolves["wolf2"][1], *common)
    assert code == 2 and "the maps go to a mesh of this connectivity in another pose" in message
    assert f"--target {wolves['wolf2'][1]}" in message
    # Another mesh altogether.
    centaur = os.path.join(DEMO, "centaur0.ply")
    message, _ = stage_error("eval", "--map", chain["zoomout"], "--target", centaur, *common)
    assert "the maps go to a mesh of 4344 vertices, but --target " + centaur + " has" in message
    # rfcorr-match's maps record their target too.
    work, maps = os.path.join(tmp, "work"), os.path.join(tmp, "maps-eval")
    run_match(tmp, wolves, "forest", work, maps, "--quiet")
    message, _ = stage_error("eval", "--map", os.path.join(maps, "wolf2.map.h5"), "--target", wolves["wolf1"][0], *common)
    assert "in another pose" in message
    # A dataset that is not there: the ones that are.
    message, _ = stage_error("eval", "--map", chain["fmap"], "--map-dataset", "map_zoom", "--target", wolves["wolf0"][1],
                             *common)
    assert "has no dataset 'map_zoom' (its point maps: /map, /map_forest" in message


def test_rfcorr_match_trains_on_the_stretched_copies_the_plans_make(tmp, wolves):
    """train.augment = 1: rfcorr-match's forest is rfcorr-train's on wolf0, its copy, wolf1, its copy, each
    copy made by rfcorr-spectrum --stretch with the factors the plans draw (printed in the copy's artifact)."""
    work, out = os.path.join(tmp, "work.augment"), os.path.join(tmp, "maps.augment")
    run_match(tmp, wolves, "forest", work, out, "--set", "train.augment=1")
    import h5py
    copies = sorted(f for f in os.listdir(work) if ".stretch" in f and f.endswith(".spectrum.h5"))
    assert [c.split(".stretch")[0] for c in copies] == ["wolf0", "wolf1"]
    tables = []
    for name in ["wolf0", "wolf1"]:
        factors = [c for c in copies if c.startswith(name + ".")][0].split(".stretch")[1].split(".spectrum")[0]
        # the name holds the factors as format_stretch writes them, up to the key after the last dot
        factors = factors.rsplit(".", 1)[0]
        spectrum, table = (os.path.join(tmp, f"{name}.copy.{k}.h5") for k in ["spectrum", "wks"])
        stage("spectrum", "--quiet", "--mesh", wolves[name][0], "--stretch", factors, "--out", spectrum)
        stage("wks", "--quiet", "--spectrum", spectrum, "--out", table)
        with h5py.File(spectrum, "r") as f:
            assert f.attrs["stretch"] == factors
        tables += [wolves[name][2], table]
    forest = os.path.join(tmp, "augment.forest.h5")
    stage("train", "--quiet", "--wks", *tables, "--out", forest, "--set", f"train.num_trees={TREES}")
    pred = os.path.join(tmp, "augment.pred.h5")
    stage("predict", "--quiet", "--forest", forest, "--wks", wolves["wolf2"][2], "--out", pred)
    np.testing.assert_array_equal(read(os.path.join(out, "wolf2.map.h5"), "map"), read(pred, "label"))
