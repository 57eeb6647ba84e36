"""Every registered measure against the transformations it promises to ignore.

For each measure and transformation the table below holds the largest absolute change
allowed (the figures the measures' docstrings and the README state), or None where the
measure is not invariant by design (paper 000's fitness reads raw coordinates and volume,
so it changes with pose and scale; the docstrings say so). A measure missing from the table
fails the test: a new measure must state its tolerances.
"""

import math

import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import CUBE, HEART, STAR, lopsided, rotated

import gielis
import gielis.aesthetics as aesthetics
from gielis import Supershape

EXACT = 1e-6
#: measure -> {transformation: largest absolute change, or None (not invariant)}
TOLERANCES = {
    "view_complexity": dict(translation=0.004, scale=0.004, permutation=0.004,
                            rotation=0.03, tessellation=0.03),
    "mirror_symmetry": dict(translation=0.003, scale=0.003, permutation=0.003,
                            rotation=0.01, tessellation=0.01),
    "paper_fitness": dict(translation=EXACT, scale=None, permutation=EXACT, rotation=None,
                          tessellation=None),
    "paper_fitness_power": dict(translation=EXACT, scale=None, permutation=EXACT,
                                rotation=None, tessellation=None),
    # the papers' equations read V̄ and σ off the formula's fine grid for a supershape
    # genome (the mesh only without one: NaN here); intricacy is angles only, and follows
    # the tessellation as a smooth surface's total curvature converges (star 3.44 -> 3.64)
    **{n: dict(translation=0, scale=0, permutation=0, rotation=0, tessellation=0)
       for n in ("fitness_eq2_p000", "fitness_eq5_p001", "fitness_eq3_p000_log10",
                 "fitness_eq2_p000_print", "fitness_eq5_p001_print",
                 "fitness_eq3_p000_log10_print")},
    "intricacy": dict(translation=EXACT, scale=EXACT, permutation=EXACT, rotation=EXACT,
                      tessellation=0.25, subdivision=1e-9),
    "radius_differential": dict(translation=0, scale=0, permutation=0, rotation=0,
                                tessellation=0),
    "faces": dict(translation=0, scale=0, permutation=0, rotation=0, tessellation=0),
    "formula_symmetry": dict(translation=0, scale=0, permutation=0, rotation=0,
                             tessellation=0),
    "normal_hist": dict(translation=EXACT, scale=EXACT, permutation=EXACT, rotation=EXACT,
                        tessellation={"normal_hist_dfn": 0.35, "normal_hist_entropy": 0.1},
                        subdivision=1e-9),
    "area_hist": dict(translation=EXACT, scale=EXACT, permutation=EXACT, rotation=EXACT,
                      tessellation={"area_hist_dfn": 0.15, "area_hist_entropy": 0.07},
                      subdivision=1e-9),
    "hist_noise": dict(translation=EXACT, scale=EXACT, permutation=EXACT, rotation=EXACT,
                       tessellation=0.25, subdivision=1e-9),
    "axis_symmetry": dict(translation=EXACT, scale=EXACT, permutation=0.01, rotation=0.01,
                          tessellation=0.01, subdivision=0.01),
    # checks at the print size in the file's own orientation (best of its six axis-aligned
    # placements): a rotation changes support_share and stable by design; the wall and
    # overhang estimates follow the tessellation (printability.py states its own figures)
    "print_checks": dict(translation=EXACT, scale=EXACT, permutation=EXACT, rotation=None,
                         tessellation={k: 0 for k in ("printable_basic", "watertight",
                                                      "winding_consistent",
                                                      "volume_positive", "parts")},
                         subdivision={k: 0 for k in ("printable_basic", "watertight",
                                                     "winding_consistent",
                                                     "volume_positive", "parts")}),
    # a ray-sampled estimate (mm): 12.0 mm on the heart moved by 0.4 (order) and 0.9
    # (pose); a box's 100 mm became 60.7 mm in one pose (printability.py's own, not stated)
    "thinnest_wall": dict(translation=0.05, scale=None, permutation=1.0, rotation=None,
                          tessellation=None, subdivision=None),
}
TOLERANCES["print_checks"]["scale"] = None  # the unit hint reads the file's own size
# genome only: without a fit's reference it is NaN with its reason, for every mesh
TOLERANCES["distance_to_original"] = dict(translation=0, scale=0, permutation=0, rotation=0,
                                          tessellation=0, subdivision=0)
SLOW = {"thinnest_wall"}
KINDS = ("translation", "scale", "permutation", "rotation", "tessellation")


def _tol(measure: str, kind: str, output: str):
    t = TOLERANCES[measure].get(kind, TOLERANCES[measure].get("tessellation"))
    return t.get(output) if isinstance(t, dict) else t


def _permuted(mesh: trimesh.Trimesh, seed: int) -> trimesh.Trimesh:
    """The same surface with vertices, faces and each face's starting corner reordered."""
    rng = np.random.default_rng(seed)
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    perm = rng.permutation(len(v))
    inv = np.empty_like(perm)
    inv[perm] = np.arange(len(v))
    f = inv[f][rng.permutation(len(f))]
    roll = rng.integers(0, 3, len(f))
    f = np.stack([np.roll(row, k) for row, k in zip(f, roll, strict=True)])  # keeps each winding
    return trimesh.Trimesh(v[perm], f, process=False)


def _moved(mesh, kind, seed=1):
    m = mesh.copy()
    if kind == "translation":
        m.apply_translation((3.5, -2.0, 7.25))
    elif kind == "scale":
        m.apply_scale(37.0)
    elif kind == "rotation":
        return rotated(mesh, seed)
    elif kind == "permutation":
        return _permuted(mesh, seed)
    return m


def _score(name, mesh, genome, renderer=None):
    views = None
    if "views" in aesthetics.get(name).needs:
        views = renderer.render(mesh)
    return aesthetics.score(mesh, views=views, genome=genome, measures=[name])


def _check(name, kind, base, other, label):
    bad = []
    for o, a in base.items():
        tol = _tol(name, kind, o)
        if tol is None or a == other[o] or (math.isnan(a) and math.isnan(other[o])):
            continue
        if not abs(other[o] - a) <= tol:
            bad.append(f"{o}: {a:.6g} -> {other[o]:.6g} (|Δ| {abs(other[o] - a):.3g} > {tol})")
    assert not bad, f"{name} under {label}: " + "; ".join(bad)


def test_every_registered_measure_states_its_tolerances():
    missing = [n for n in aesthetics.measures() if n not in TOLERANCES]
    assert not missing, f"add tolerances for {missing} to TOLERANCES"
    for n, t in TOLERANCES.items():
        assert set(KINDS) <= set(t), n


def _mesh_measures():
    return [n for n, m in aesthetics.measures().items() if "views" not in m.needs]


def _params(names):
    return [pytest.param(n, marks=pytest.mark.slow) if n in SLOW else n for n in names]


@pytest.mark.parametrize("name", _params(_mesh_measures()))
@pytest.mark.parametrize("kind", ["translation", "scale", "permutation", "rotation"])
def test_mesh_measures_under_pose_scale_and_order(name, kind):
    heart = Supershape(**HEART).mesh(40)
    for mesh, genome, poses in ((heart, HEART, (1, 2, 3)), (lopsided(), None, (1, 2)),
                                (trimesh.creation.box(), None, (1, 2, 3, 4))):
        base = _score(name, mesh, genome)
        for seed in poses if kind in ("rotation", "permutation") else (1,):
            _check(name, kind, base, _score(name, _moved(mesh, kind, seed), genome),
                   f"{kind} {seed}")


@pytest.mark.parametrize("name", _params(_mesh_measures()))
def test_mesh_measures_under_tessellation(name):
    for genes in (STAR, CUBE, HEART):
        vals = [_score(name, Supershape(**genes).mesh(r), genes) for r in (32, 64, 96)]
        for v in vals[1:]:
            _check(name, "tessellation", vals[0], v, "resolution 32 / 64 / 96")
    for mesh in (lopsided(), trimesh.creation.icosphere(2)):  # a user's file, subdivided
        _check(name, "subdivision", _score(name, mesh, None),
               _score(name, mesh.subdivide(), None), "midpoint subdivision")


def _view_measures():
    return [n for n, m in aesthetics.measures().items() if "views" in m.needs]


@pytest.mark.parametrize("name", _view_measures())
def test_view_measures_under_pose_scale_order_and_tessellation(name, renderer):
    star = Supershape(**STAR).mesh(64)
    base = _score(name, star, None, renderer)
    for kind in ("translation", "scale", "permutation"):
        _check(name, kind, base, _score(name, _moved(star, kind), None, renderer), kind)
    poses = [_score(name, rotated(star, s), None, renderer) for s in (1, 2, 3, 4)]
    for o in base:  # every pose within the tolerance of the poses' mean
        vals = np.array([base[o]] + [p[o] for p in poses])
        tol = _tol(name, "rotation", o)
        assert np.abs(vals - vals.mean()).max() <= tol, (name, o, vals)
    res = [_score(name, Supershape(**STAR).mesh(r), None, renderer) for r in (32, 96)]
    for v in res:
        _check(name, "tessellation", base, v, "resolution 32 / 96 against 64")


@pytest.mark.parametrize("name", ["normal_hist", "area_hist", "axis_symmetry"])
def test_a_float32_file_scores_like_its_float64_mesh(name):
    # binary STL stores float32: flat edges and equal faces must still read as 0
    for mesh in (Supershape(**STAR).mesh(64), lopsided()):
        m32 = trimesh.Trimesh(np.asarray(mesh.vertices, dtype=np.float32).astype(np.float64),
                              mesh.faces, process=False)
        a, b = _score(name, mesh, None), _score(name, m32, None)
        assert b == pytest.approx(a, abs=1e-3), name


def test_scores_after_max_triangles_simplification_match_the_original(tmp_path):
    """``gielis score --max-triangles`` simplifies a fine mesh before scoring: its scores
    (the JSON a user reads) stay within each measure's tessellation tolerance of the
    original's, and the record says it was simplified.

    Bug guarded: the simplified mesh scored in another frame or scale (a lost transform,
    flipped normals, holes punched by the decimation), or the original's scores reported
    for a mesh that was never simplified.
    """
    from gielis.cli.main import main
    from gielis.filescore.outputs import read_results

    src = tmp_path / "star.stl"
    gielis.export_mesh(Supershape(**STAR).mesh(128), src)  # 32 512 triangles
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["score", str(src), "--json", str(a), "--max-triangles", "0"]) == 0
    assert main(["score", str(src), "--json", str(b), "--max-triangles", "8000"]) == 0
    (orig,), (simple,) = read_results(a), read_results(b)
    assert orig.simplified_from is None and simple.simplified_from == orig.triangles
    assert simple.triangles <= 8000 < orig.triangles
    bad = []
    # area_hist reads the triangles themselves (their areas' distribution): a decimated mesh
    # has other triangles, so it is not expected to hold (0.32 -> 0.01 on this star)
    for name, m in aesthetics.measures().items():
        for o in m.outputs:
            if o not in orig.scores or name == "area_hist":
                continue
            x, y = orig.scores[o], simple.scores[o]
            tol = _tol(name, "tessellation", o)
            if tol is None or (math.isnan(x) and math.isnan(y)):
                continue
            if not abs(x - y) <= tol:
                bad.append(f"{o}: {x:.6g} -> {y:.6g} (> {tol})")
    assert len(orig.scores) >= 10 and not bad, bad
