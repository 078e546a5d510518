"""rfcorr from Python: dense point-to-point correspondences between deformable shapes, learned from a few
examples (Rodola, Rota Bulo, Windheuser, Vestner, Cremers, CVPR 2014), numpy in and out.

The functions are the library calls the stages make (build/bin/rfcorr-*), with the same options and defaults:
each keyword is a key of the stage's config section (configs/default.json; ``rfcorr.defaults("train")``
lists one), and a whole section of another stage is given as a dict (``refine={"k_end": 60}``). Results are
those of the stages, bit for bit where the stage is deterministic (tests/python). Bad input raises
``rfcorr.InputError`` (``UsageError`` for options, ``NumericalError``, ``IoError``; all ``rfcorr.Error``)
with the stage's message. Long calls release the GIL.

Arrays: vertices ``V`` (n, 3) of any real dtype (float32 included), faces ``F`` (m, 3) int32 or int64, 0-based,
C or Fortran order. Vertex order is kept: index i of every output is vertex i of the input.

Direction: a point map ``T`` from a test shape M to a reference R holds one vertex of R per vertex of M:
``T[m]`` is the reference vertex that test vertex m is mapped to.

A worked example: examples/match_demo.py. Progress on stderr is off by default: ``rfcorr.set_quiet(False)``.
"""
import os as _os

# As rfcorr-spectrum and rfcorr-wks run (common/stage/cli.hpp tune_process): idle OpenMP workers sleep at once
# instead of spinning. libgomp reads this when it is loaded, i.e. with the compiled module just below, so it is
# set before (unless you set it, or RFCORR_NO_TUNING=1). Measured on TOSCA cat2 (27,894 vertices) on this
# loaded 2-core machine: rfcorr.spectrum 24-27 s spinning, 5.7 s sleeping, rfcorr-spectrum 3.5 s
# (bench/python/README.md). A later libgomp user in the same process inherits it.
if _os.environ.get("RFCORR_NO_TUNING", "0") in ("", "0") and "GOMP_SPINCOUNT" not in _os.environ:
    _os.environ.setdefault("OMP_WAIT_POLICY", "passive")

# Every result is a numpy array: without numpy the module would import and fail at its first call instead.
try:
    import numpy as _np  # noqa: E402,F401
except ImportError as _e:  # pragma: no cover - depends on the interpreter
    raise ImportError("rfcorr needs numpy, which this Python (" + __import__("sys").executable + ") does not have: "
                      "install it (apt install python3-numpy, or pip install numpy)") from _e

# write_viewer inlines three.js: an installed package (pip install .) carries its own copy beside this file,
# the build tree's module finds the build's.
_three_js = _os.path.join(_os.path.dirname(__file__), "three.cjs")
if _os.path.exists(_three_js) and not _os.environ.get("RFCORR_THREE_JS"):
    _os.environ["RFCORR_THREE_JS"] = _three_js

from . import _rfcorr as _core  # noqa: E402
from ._rfcorr import (Error, Forest, InputError, IoError, NumericalError, Shape, UsageError, WksTable,  # noqa: F401,E402
                      defaults, set_quiet, set_threads)

__all__ = ["read_mesh", "spectrum", "wks", "fps", "geodesics", "Shape", "Forest", "WksTable", "match", "evaluate",
           "labels_from_points", "MatchResult", "plot_curves",
           "colorize", "write_viewer", "defaults", "set_quiet", "set_threads", "Error", "InputError", "UsageError",
           "NumericalError", "IoError"]


def read_mesh(mesh):
    """Reads a mesh file (OFF, PLY, OBJ, TOSCA .mat) or a spectrum artifact's mesh (.h5), as the stages do
    (docs/mesh-input.md: unusable meshes raise InputError naming the file and line). Also takes a mesh in
    memory, checked as the stages check a file's: a ``(V, F)`` pair of arrays or an object with ``.vertices``
    and ``.faces`` (a trimesh.Trimesh; a meshio Mesh as ``(m.points, m.cells_dict["triangle"])``).

    Returns ``(V, F)``: float64 (n, 3) positions and int32 (m, 3) 0-based faces, in the file's vertex order.
    """
    if isinstance(mesh, str) or hasattr(mesh, "__fspath__"):
        mesh = _os.fspath(mesh)
    return _core.read_mesh(mesh)


def spectrum(V, F, k=None, **options):
    """The first k eigenpairs of the cotangent Laplacian of the mesh scaled to unit area (rfcorr-spectrum):
    ``W phi = lambda A phi`` with the lumped mass A.

    ``k`` is ``spectrum.num_eigenpairs`` (default from the stage's section); other keywords are the
    "spectrum" section's keys (mass, shift, tolerance, ...).

    Returns ``(evals, evecs, mass)``: k eigenvalues ascending, the (n, k) A-orthonormal eigenvectors (float64
    holding the float32 values the spectrum artifact stores, so that everything computed from them is what
    the stages compute) and the n lumped masses (summing to 1).
    """
    return _core.spectrum(V, F, k=k, **options)


def wks(evals, evecs, num_components=1, V=None, F=None, mass=None, **options):
    """The WKS table of rfcorr-wks from a spectrum: p(x; e, k) over the "wks" section's grid of energies and
    eigenpair counts (paper Eq. 5), the forest's features, followed by its orientation rows (pseudo-scalars
    that tell left from right, ``wks.orientation_energies``; docs/orientation.md) when the mesh is given.

    ``V, F``: the mesh given to ``rfcorr.spectrum`` and ``mass`` its third result; with them the table is
    the one rfcorr-wks writes, row for row. Without them it has the WKS rows only (a forest trained on the
    stages' tables refuses it).

    Returns a ``WksTable``: ``.values`` float32 (n_k * n_e + n_pairs, n) feature-major (row ik * n_e + ie is
    p(.; energies[ie], k_values[ik]), as the artifact's /values), ``.energies``, ``.k_values``, ``.sigma``.
    """
    return _core.wks(evals, evecs, num_components=num_components, V=V, F=F, mass=mass, **options)


def fps(V, F, n=None, return_radius=False, **options):
    """Farthest point samples of the vertices (rfcorr-fps): ``n`` is ``fps.num_samples``; other keywords are
    the "fps" section's (seed, metric euclidean|geodesic, geodesic_method).

    Returns the int32 sample vertices in the order taken (and their covering radii with return_radius).
    """
    return _core.fps(V, F, n=n, return_radius=return_radius, **options)


def geodesics(V, F, sources=None, method=None, **options):
    """Geodesic distances from source vertices to every vertex (rfcorr-geodesics): ``method`` is
    ``geodesics.method`` (heat by default, or exact: CGAL, seconds per source at 50K vertices).

    ``sources``: a vertex, a list of vertices, or None for all of them (all pairs: n x n floats).
    Returns a float64 (n_sources, n_vertices) array, row s = distances from sources[s] (+inf where a vertex
    cannot be reached). The stage writes the same values as float32.
    """
    return _core.geodesics(V, F, sources=sources, method=method, **options)


def match(test, reference, forest, method="regularized", reference_labels=None, reference_free=False, sym=None,
          return_details=False, **sections):
    """Matches a test shape M to a reference R: the forest's prediction for M, then the paper's
    regularisation (farthest point samples, game-theoretic sparse matches, Eq. 16) and, with
    ``method="zoomout"``, ZoomOut; ``method="forest"`` stops at the forest's most likely labels. The same
    library call as rfcorr-match, giving what rfcorr-predict, -fps, -gtmatch, -fmap and -refine give.

    ``test``, ``reference``: ``rfcorr.Shape`` objects (their spectra are computed once and kept), mesh paths,
    or ``(V, F)`` pairs. R must carry the forest's labels: the canonical training shape (first of
    Forest.train), a shape in vertex correspondence with it, or give ``reference_labels`` (one label per
    vertex of R, -1 for none, or a labelling file). Options by section: ``fps={...}``, ``gtmatch={...}``,
    ``geodesics={...}``, ``fmap={...}``, ``refine={...}``, ``predict={...}``.

    ``reference_free=True`` matches two shapes without a reference (paper Sec. 3.2, Eq. 18), as the vlasic
    experiment matches its pairs and ``rfcorr-match --reference-free`` does: ``reference`` is then any
    shape N (the forest need not have seen it, and it needs no labels), predicted like M; the candidates and
    the start of the regularisation come from the functional map of the two predictions. The map still goes
    M -> N.

    ``sym``: the reference's left/right symmetry map, with which the regularised map (and the map before and
    after ZoomOut) keeps the side its orientation says is right (``fmap={"orientation": ...}``,
    ``refine={...}``), as the pipelines run rfcorr-fmap and rfcorr-refine with ``--sym``. None or "auto"
    (default): the reference's own, computed as rfcorr-symmetry computes it on its spectrum (``symmetry={...}``
    options) and not used, with a warning, when its reflected surface lies farther than
    ``fmap.orientation_max_residual`` from the surface; an int array (one mirror vertex per reference vertex,
    -1 for none); a file as rfcorr-fmap's ``--sym`` reads it; False: no side decision.

    Returns the point map M -> R: an int32 array with one vertex of R per vertex of M (``T[m]`` is the image
    of test vertex m). With ``return_details``, a dict with every map (map_forest, map_regularized,
    map_zoomout, ...), the samples, the matches, the functional maps, ``side_decided``, ``side_retried`` and
    ``side_local`` (ZoomOut ran again with the side decided vertex by vertex, and that map was kept), ``sym`` (the
    reference's symmetry map used, for ``evaluate(..., symmetry=...)``; None without one): a ``MatchResult``.
    """
    result = _core.match(test, reference, forest, method=method, reference_labels=reference_labels,
                         reference_free=reference_free, sym=sym, return_details=return_details, **sections)
    return MatchResult(result, method=method) if return_details else result


class MatchResult(dict):
    """What ``match(..., return_details=True)`` returns: a dict of every map and intermediate (its keys are
    listed by ``match``), printed as a one-line summary: the method, the vertex counts, the confidence and
    whether the side was decided."""

    def __init__(self, details, method):
        super().__init__(details)
        self.method = method

    def __repr__(self):
        confidence = self.get("confidence", {})
        value = confidence.get("value", float("nan"))
        return ("<rfcorr.MatchResult: " + self.method + " map of " + str(len(self["map"])) + " test vertices, " +
                str(len(self.get("samples", []))) + " samples, " + str(len(self.get("matches", {}).get("p", []))) +
                " matches, confidence " + format(value, ".2f") +
                (", side decided" if self.get("side_decided") else ", side not decided") + ">")


def plot_curves(results, labels=None, ax=None, max_error=0.25, symmetric=False, **plot_options):
    """Draws the cumulative error curves of ``evaluate`` results with matplotlib (paper Fig. 5 and 8): the
    share of evaluated points whose error is at most e, for e from 0 to ``max_error`` (errors in units of
    sqrt(Area) of the target).

    ``results``: one ``evaluate`` result, a list of them, or a dict {label: result}. ``labels``: one per
    result (a dict's keys are used otherwise). ``symmetric=True`` draws the symmetry-aware errors (results
    evaluated with ``symmetry=`` or ``sym_points=``). ``ax``: a matplotlib Axes to draw on (default: a new
    figure's). Other keywords go to ``Axes.plot``. Returns the Axes; ``ax.figure.savefig("curves.png")``
    writes it.
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("rfcorr.plot_curves needs matplotlib (apt install python3-matplotlib, or pip install "
                          "matplotlib)") from e
    if isinstance(results, dict) and "errors" in results:
        results = [results]
    if isinstance(results, dict):
        labels = list(results.keys()) if labels is None else labels
        results = list(results.values())
    results = list(results)
    if labels is None:
        labels = [None] * len(results) if len(results) == 1 else ["map " + str(i + 1) for i in range(len(results))]
    if len(labels) != len(results):
        raise ValueError("rfcorr.plot_curves: " + str(len(labels)) + " labels for " + str(len(results)) + " results")
    if ax is None:
        ax = plt.figure().add_subplot()
    for result, label in zip(results, labels):
        key = "errors_symmetric" if symmetric else "errors"
        if key not in result:
            raise ValueError("rfcorr.plot_curves: a result has no " + key + " (plot evaluate()'s results" +
                             ("; for symmetric=True evaluated with symmetry= or sym_points=)" if symmetric else ")"))
        errors = _np.sort(_np.asarray(result[key], dtype=float))
        thresholds = _np.linspace(0.0, max_error, 256)
        share = _np.searchsorted(errors, thresholds, side="right") / max(len(errors), 1) * 100.0
        ax.plot(thresholds, share, label=label, **plot_options)
    ax.set_xlim(0.0, max_error)
    ax.set_ylim(0.0, 100.0)
    ax.set_xlabel("geodesic error / sqrt(area)")
    ax.set_ylabel("% of points" + (" (symmetric)" if symmetric else ""))
    if any(label is not None for label in labels):
        ax.legend(loc="lower right")
    ax.grid(True, alpha=0.3)
    return ax


def evaluate(map, target, truth=None, symmetry=None, points=None, sym_points=None, truth_pairs=None, **options):
    """The geodesic error of a point map M -> N against the ground truth (rfcorr-eval, paper Eq. 19):
    ``d_N(map[m], truth[m]) / sqrt(Area(N))`` on a seeded sample of the test vertices (``num_samples``).

    ``map``: one vertex of the target N per vertex of M (the direction of ``match``). ``target``: a Shape,
    path or ``(V, F)`` of N. ``truth``: M -> N (None = identity, an array, or a file as rfcorr-eval reads
    it); ``symmetry``: N's left/right map for symmetry-aware errors. Keywords: the "eval" section's keys
    (method exact|heat, num_samples, seed, ...).

    Shapes that do not share a mesh (rfcorr-eval's --points, --sym-points, --truth-pairs): ``points=(A, B)``,
    the common points of M and of N (files such as FAUST_r's NAME.vts, read with ``truth_base``, default 1, or
    0-based int arrays; entry k of each is the shape's vertex at common point k), every point evaluated;
    ``sym_points``: N's mirrored common points (NAME.sym.vts); ``truth_pairs``: a file of "m n" pairs.

    Returns a dict: mean, within_005, within_010, auc, count, the evaluated vertices and their errors, and
    the same under "symmetric" when a symmetry map is given.
    """
    return _core.evaluate(map, target, truth=truth, symmetry=symmetry, points=points, sym_points=sym_points,
                          truth_pairs=truth_pairs, **options)


def labels_from_points(shape, reference, points=None, reference_points=None, pairs=None, **options):
    """The labels of a training shape that does not share the reference's mesh, as rfcorr-labels makes them:
    each vertex labelled by a vertex of the reference, for ``Forest.train(..., labels=[...])`` with the
    reference as the first (canonical) shape.

    ``points``, ``reference_points``: the two shapes' common points (files such as FAUST_r's NAME.vts, read
    with ``base``, default 1, or 0-based int arrays; entry k of each is the shape's vertex at common point k),
    or ``pairs``: a file of "shape-vertex reference-vertex" pairs. Keywords: the "labels" section's keys
    (base, uncovered nearest|exclude: what the vertices no point names get).

    Returns an int32 array, one label per vertex of ``shape`` (-1 = unlabelled).
    """
    return _core.labels_from_points(shape, reference, points=points, reference_points=reference_points, pairs=pairs,
                                    **options)


def colorize(test, reference, map):
    """The colours of rfcorr-colorize (paper Fig. 1) for a point map M -> R (one vertex of R per vertex of
    M): R coloured by position, each test vertex m in the colour of map[m]. Returns ``(test_rgb,
    reference_rgb)``, uint8 (n, 3) arrays.
    """
    return _core.colorize(test, reference, map)


def write_viewer(path, test, reference, map, title="rfcorr: test -> reference"):
    """Writes the viewer page of rfcorr-colorize --html: one self-contained HTML file (three.js inlined) with
    M and R side by side in the colours of ``colorize``; drag turns them, hovering a test vertex m marks m
    and its image map[m] (the map goes M -> R, one vertex of R per vertex of M).
    """
    _core.write_viewer(_os.fspath(path), test, reference, map, title)
