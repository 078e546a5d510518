"""Correspondence files in the one-call paths: rfcorr-match --train-points / --train-pairs against the chain
rfcorr-labels -> rfcorr-train the plans run, rfcorr.labels_from_points against rfcorr-labels, and
rfcorr.evaluate(points=..., truth_pairs=...) against rfcorr-eval --points / --truth-pairs; each refusal's message.

The data: wolf1 with its vertices shuffled (a shape that does not share wolf0's vertex order), and common-point
files of every third vertex of wolf0 (1-based, as FAUST_r's .vts), so the true labels are known."""
import os

import h5py
import numpy as np
import pytest

import rfcorr
from conftest import TREES, read, stage, stage_error


@pytest.fixture(scope="module")
def scan(tmp, wolves):
    """wolf1 shuffled (wolf1s.off: its vertex j is wolf1's vertex perm[j]), the common points of wolf0 and
    wolf1s, and the pair file of the same correspondences."""
    V, F = rfcorr.read_mesh(wolves["wolf1"][0])
    perm = np.random.default_rng(7).permutation(len(V))
    inverse = np.argsort(perm)
    mesh = os.path.join(tmp, "wolf1s.off")
    with open(mesh, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(f, V[perm], fmt="%.17g")
        np.savetxt(f, np.column_stack([np.full(len(F), 3), inverse[F]]), fmt="%d")
    common = np.arange(0, len(V), 3)  # wolf0's (and wolf1's) vertices at the common points
    points = {"wolf0": os.path.join(tmp, "wolf0.vts"), "wolf1s": os.path.join(tmp, "wolf1s.vts")}
    np.savetxt(points["wolf0"], common + 1, fmt="%d")
    np.savetxt(points["wolf1s"], inverse[common] + 1, fmt="%d")
    pairs = os.path.join(tmp, "wolf1s-wolf0.pairs.txt")
    np.savetxt(pairs, np.column_stack([inverse[common], common]) + 1, fmt="%d")
    spectrum, wks = os.path.join(tmp, "wolf1s.spectrum.h5"), os.path.join(tmp, "wolf1s.wks.h5")
    stage("spectrum", "--quiet", "--mesh", mesh, "--out", spectrum)
    stage("wks", "--quiet", "--spectrum", spectrum, "--out", wks)
    return {"mesh": mesh, "perm": perm, "common": common, "points": points, "pairs": pairs, "wks": wks}


def labels_file(path):
    return np.loadtxt(path, dtype=np.int64, comments="#")


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


@pytest.fixture(scope="module")
def labels_chain(tmp, wolves, scan):
    """rfcorr-labels for wolf1s (common points and pairs), then rfcorr-train on wolf0 (identity) and wolf1s."""
    out = {}
    for kind, args in [("points", ["--points", scan["points"]["wolf1s"], "--reference-points", scan["points"]["wolf0"]]),
                       ("pairs", ["--pairs", scan["pairs"]])]:
        labels = os.path.join(tmp, f"wolf1s.{kind}.labels.txt")
        stage("labels", "--quiet", "--mesh", scan["mesh"], "--reference", wolves["wolf0"][0], *args, "--out", labels)
        forest = os.path.join(tmp, f"{kind}.forest.h5")
        stage("train", "--quiet", "--wks", wolves["wolf0"][2], scan["wks"], "--labels", "identity", labels,
              "--out", forest, "--set", f"train.num_trees={TREES}")
        out[kind] = {"labels": labels, "forest": forest}
    return out


def test_the_labels_are_the_true_correspondence(scan, labels_chain):
    labels = labels_file(labels_chain["points"]["labels"])
    named = np.zeros(len(labels), bool)
    named[np.argsort(scan["perm"])[scan["common"]]] = True
    # Every vertex a common point names is labelled by its own vertex of wolf0; the rest by a nearest named one.
    np.testing.assert_array_equal(labels[named], scan["perm"][named])
    assert (labels >= 0).all()
    np.testing.assert_array_equal(labels_file(labels_chain["pairs"]["labels"]), labels)


def run_match(tmp, wolves, scan, work, out, *extra):
    return stage("match", "--train", wolves["wolf0"][0], scan["mesh"], "--reference", wolves["wolf0"][0],
                 "--test", wolves["wolf2"][0], "--work", work, "--out", out, "--method", "forest",
                 "--sym", "none", "--set", f"train.num_trees={TREES}", *extra)


@pytest.mark.parametrize("kind", ["points", "pairs"])
def test_rfcorr_match_with_correspondence_files_is_rfcorr_labels_then_rfcorr_train(tmp, wolves, scan, labels_chain, kind):
    files = (["--train-points", scan["points"]["wolf0"], scan["points"]["wolf1s"],
              "--reference-points", scan["points"]["wolf0"]] if kind == "points" else
             ["--train-pairs", "identity", scan["pairs"]])
    out, work = os.path.join(tmp, "maps-" + kind), os.path.join(tmp, "work-" + kind)
    r = run_match(tmp, wolves, scan, work, out, *files)
    assert "vertices named by" in r.stderr
    made = [f for f in os.listdir(work) if f.endswith(".labels.txt")]
    assert len(made) == 1 and made[0].startswith("wolf1s."), made
    np.testing.assert_array_equal(labels_file(os.path.join(work, made[0])), labels_file(labels_chain[kind]["labels"]))
    with h5py.File(os.path.join(out, "wolf2.map.h5"), "r") as f:
        forest = f.attrs["forest"]
    # The same forest as rfcorr-train's on rfcorr-labels' file: every dataset equal.
    ours, theirs = datasets(forest), datasets(labels_chain[kind]["forest"])
    assert sorted(ours) == sorted(theirs)
    for name in ours:
        np.testing.assert_array_equal(ours[name], theirs[name], err_msg=name)
    # A second call reuses the labels.
    again = run_match(tmp, wolves, scan, work, out, *files)
    assert "reusing its labels" in again.stderr


def test_rfcorr_match_correspondence_messages(tmp, wolves, scan):
    out = os.path.join(tmp, "bad")
    vts = scan["points"]["wolf1s"]
    message, code = stage_error("match", "--train", wolves["wolf0"][0], scan["mesh"], "--labels", "identity", vts,
                                "--reference", wolves["wolf0"][0], "--test", wolves["wolf2"][0],
                                "--work", os.path.join(tmp, "w-bad"), "--out", out)
    assert code == 1 and f"--labels {vts}: a common-point file" in message and "--train-points" in message
    assert not os.path.exists(os.path.join(tmp, "w-bad"))  # refused before any work
    message, _ = stage_error("match", "--train", wolves["wolf0"][0], "--reference", wolves["wolf0"][0],
                             "--reference-labels", vts, "--test", wolves["wolf2"][0], "--work", os.path.join(tmp, "w-bad"),
                             "--out", out)
    assert "--reference-points" in message
    cases = [
        (["--train-points", scan["points"]["wolf0"], vts], "--train-points and --reference-points go together"),
        (["--train-points", vts, "--reference-points", scan["points"]["wolf0"]],
         "--train-points names 1 files for 2 --train meshes"),
        (["--train-points", scan["points"]["wolf0"], vts, "--reference-points", scan["points"]["wolf0"],
          "--labels", "identity", "identity"], "give --labels or --train-points, not both"),
        (["--train-pairs", "identity", scan["pairs"], "--train-points", vts, vts, "--reference-points", vts],
         "give --train-points (with --reference-points) or --train-pairs, not both"),
        (["--train-pairs", "identity", scan["pairs"], "--reference-labels", scan["pairs"]],
         "--reference-labels with --train-pairs"),
        (["--train-pairs", "identity", scan["pairs"], "--set", "train.label_base=1"], "train.label_base applies to --labels"),
    ]
    for extra, expected in cases:
        message, code = stage_error("match", "--train", wolves["wolf0"][0], scan["mesh"], "--reference", wolves["wolf0"][0],
                                    "--test", wolves["wolf2"][0], "--work", os.path.join(tmp, "w-bad"), "--out", out, *extra)
        assert code == 1 and expected in message, (extra, message)
    # The files are checked as rfcorr-labels checks them: an index out of range names the file and its line.
    broken = os.path.join(tmp, "broken.vts")
    lines = open(vts).read().splitlines()
    lines[4] = "99999"
    open(broken, "w").write("\n".join(lines) + "\n")
    message, _ = stage_error("match", "--train", wolves["wolf0"][0], scan["mesh"], "--reference", wolves["wolf0"][0],
                             "--test", wolves["wolf2"][0], "--work", os.path.join(tmp, "w-bad"), "--out", out,
                             "--train-points", "identity", broken, "--reference-points", scan["points"]["wolf0"])
    labels_message, _ = stage_error("labels", "--mesh", scan["mesh"], "--reference", wolves["wolf0"][0],
                                    "--points", broken, "--reference-points", scan["points"]["wolf0"],
                                    "--out", os.path.join(tmp, "x.txt"))
    assert message == labels_message and f"{broken}: line 5" in message
    help_text = stage("match", "--help").stdout
    assert "--train-points" in help_text and "--reference-points" in help_text and "--train-pairs" in help_text
    # rfcorr-train names the stage that reads such a file.
    message, _ = stage_error("train", "--wks", wolves["wolf0"][2], scan["wks"], "--labels", "identity", vts,
                             "--out", os.path.join(tmp, "f.h5"))
    assert "rfcorr-labels --points" in message


def test_python_labels_from_points_is_rfcorr_labels(tmp, wolves, scan, labels_chain):
    expected = labels_file(labels_chain["points"]["labels"])
    L = rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=scan["points"]["wolf1s"],
                                  reference_points=scan["points"]["wolf0"])
    np.testing.assert_array_equal(L, expected)
    # Arrays are 0-based vertices.
    A = np.loadtxt(scan["points"]["wolf1s"], dtype=np.int64) - 1
    B = np.loadtxt(scan["points"]["wolf0"], dtype=np.int64) - 1
    np.testing.assert_array_equal(rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=A,
                                                            reference_points=B), expected)
    np.testing.assert_array_equal(rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], pairs=scan["pairs"]),
                                  expected)
    excluded = rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=A, reference_points=B,
                                         uncovered="exclude")
    assert (excluded == -1).sum() == len(expected) - len(A)
    with pytest.raises(rfcorr.UsageError, match="points= and reference_points= go together"):
        rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=A)
    with pytest.raises(rfcorr.UsageError, match=r"give points= and reference_points=, or pairs="):
        rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0])
    with pytest.raises(rfcorr.InputError, match="reference_points: has 10 common points, but the other shape's have"):
        rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=A, reference_points=B[:10])
    with pytest.raises(rfcorr.InputError, match="points: entry 0: vertex 4344 is outside 0..4343"):
        rfcorr.labels_from_points(scan["mesh"], wolves["wolf0"][0], points=np.full(len(B), 4344), reference_points=B)
    # A common-point file given as a labelling is refused, naming the function that reads it.
    with pytest.raises(rfcorr.UsageError, match=r"a common-point file .* rfcorr.labels_from_points"):
        rfcorr.Forest.train([wolves["wolf0"][0], scan["mesh"]], labels=[None, scan["points"]["wolf1s"]], num_trees=1)
    # The labels train the forest rfcorr-train trains on rfcorr-labels' file.
    f = rfcorr.Forest.train([wolves["wolf0"][0], scan["mesh"]], labels=[None, L], num_trees=TREES)
    path = os.path.join(tmp, "py.forest.h5")
    f.save(path)
    ours, theirs = datasets(path), datasets(labels_chain["points"]["forest"])
    for name in theirs:
        np.testing.assert_array_equal(ours[name], theirs[name], err_msg=name)


def test_python_evaluate_at_points_is_rfcorr_eval(tmp, wolves, scan):
    # A map wolf1s -> wolf0: the truth through the shuffle, with a few vertices off.
    T = scan["perm"].astype(np.int32).copy()
    T[:200] = 0
    mapfile = os.path.join(tmp, "wolf1s.map.txt")
    np.savetxt(mapfile, T, fmt="%d")
    sym = os.path.join(tmp, "wolf0.sym.h5")
    stage("symmetry", "--quiet", "--mesh", wolves["wolf0"][1], "--out", sym)
    for args, kwargs in [(["--points", scan["points"]["wolf1s"], scan["points"]["wolf0"]],
                          {"points": (scan["points"]["wolf1s"], scan["points"]["wolf0"])}),
                         (["--points", scan["points"]["wolf1s"], scan["points"]["wolf0"], "--sym", sym],
                          {"points": (scan["points"]["wolf1s"], scan["points"]["wolf0"]), "symmetry": sym}),
                         (["--truth-pairs", scan["pairs"]], {"truth_pairs": scan["pairs"]})]:
        out = os.path.join(tmp, "pts.eval.h5")
        stage("eval", "--quiet", "--map", mapfile, "--target", wolves["wolf0"][0], "--out", out, *args,
              "--set", "eval.method=heat", "--set", "eval.num_samples=0")
        r = rfcorr.evaluate(T, wolves["wolf0"][0], method="heat", num_samples=0, **kwargs)
        with h5py.File(out, "r") as f:
            np.testing.assert_array_equal(r["vertices"], f["vertices"][()])
            np.testing.assert_array_equal(r["errors"], f["error"][()])
        assert r["count"] == len(scan["common"]) and 0.9 < r["within_005"] < 1  # the 200 vertices off
        assert ("symmetric" in r) == ("symmetry" in kwargs)
    # The arrays are 0-based.
    A = np.loadtxt(scan["points"]["wolf1s"], dtype=np.int64) - 1
    B = np.loadtxt(scan["points"]["wolf0"], dtype=np.int64) - 1
    from_files = rfcorr.evaluate(T, wolves["wolf0"][0], method="heat",
                                 points=(scan["points"]["wolf1s"], scan["points"]["wolf0"]))
    np.testing.assert_array_equal(rfcorr.evaluate(T, wolves["wolf0"][0], method="heat", points=(A, B))["errors"],
                                  from_files["errors"])
    # Messages name the keywords.
    with pytest.raises(rfcorr.InputError, match=r"\(give truth=, truth_pairs= or points=\)"):
        rfcorr.evaluate(T[:100], wolves["wolf0"][0])
    with pytest.raises(rfcorr.UsageError, match="give one ground truth: truth=, truth_pairs= or points="):
        rfcorr.evaluate(T, wolves["wolf0"][0], truth=T, points=(A, B))
    with pytest.raises(rfcorr.UsageError, match="sym_points= belongs to points="):
        rfcorr.evaluate(T, wolves["wolf0"][0], sym_points=B)
    with pytest.raises(rfcorr.UsageError, match="points= takes two common-point files or arrays"):
        rfcorr.evaluate(T, wolves["wolf0"][0], points=A)
