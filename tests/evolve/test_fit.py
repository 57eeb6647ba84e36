"""``gielis fit`` and runs seeded from a fit (issue 28).

The oracle of every distance here is computed in the test, independently of the fit: the
fitted shape is rebuilt from the genes the fit wrote, placed by the placement it wrote,
and compared with the original by dense surface samples (nearest neighbours both ways).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from gielis.cli import main
from gielis.evolve.config import RunConfig
from gielis.evolve.fit import Fit, fit_mesh
from gielis.evolve.runner import run_evolution
from gielis.evolve.store import RunStore
from gielis.shapes import Supershape, export_mesh, space
from gielis.shapes.radial import direction_grid, directions, mesh_radii

#: The round trip's promise: the fitted surface lies within 3 % of the object's
#: bounding-box diagonal (symmetric Chamfer distance) of the original.
ROUND_TRIP_CHAMFER = 0.03
#: The same for donuts, fitted by differential evolution on the Chamfer distance itself.
DONUT_ROUND_TRIP = 0.05


def _chamfer(a: trimesh.Trimesh, b: trimesh.Trimesh, n: int = 30_000) -> float:
    pa = trimesh.sample.sample_surface(a, n, seed=11)[0]
    pb = trimesh.sample.sample_surface(b, n, seed=12)[0]
    return 0.5 * (cKDTree(pb).query(pa)[0].mean() + cKDTree(pa).query(pb)[0].mean())


def _fitted_from_json(path) -> trimesh.Trimesh:
    """The fitted shape as a user rebuilds it from the JSON: genes, then the placement."""
    d = json.loads(path.read_text())
    m = Supershape.from_dict(d["genome"]).mesh(160)
    c, s = math.cos(d["alpha"]), math.sin(d["alpha"])
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    m.vertices = np.asarray(d["centre"]) + d["scale"] * (m.vertices @ rz.T) @ np.asarray(d["axes"])
    return m


def _round_trip(task):
    """Mesh a genome, write it as STL, fit the file back; the test's own distance."""
    rng_name, genome, folder = task
    from pathlib import Path

    from gielis.cli.fit import fit_file

    shape = space(rng_name).shape(genome)
    mesh = shape.mesh() if rng_name == "donut" else shape.mesh(shape.resolution_for("render"))
    path = Path(folder) / (rng_name + "-" + "-".join(f"{v:g}" for v in genome.values()) + ".stl")
    export_mesh(mesh, path)
    fit, _ = fit_file(path, range=rng_name, up="z", progress=False)
    if rng_name == "donut":
        fitted = fit.mesh()
        back = trimesh.load(path, force="mesh")
        d = _chamfer(back, fitted) / float(np.linalg.norm(back.extents))
        return rng_name, genome, fit.genome, d, fit.chamfer_relative
    out = path.with_suffix(".json")
    out.write_text(json.dumps(fit.to_dict(), allow_nan=False))
    back = trimesh.load(path, force="mesh")
    d = _chamfer(back, _fitted_from_json(out)) / float(np.linalg.norm(back.extents))
    return rng_name, genome, fit.genome, d, fit.chamfer_relative


@pytest.mark.slow
def test_round_trip_of_random_genomes_through_stl(tmp_path):
    """20 random genomes of five ranges and 5 donuts, exported to STL and fitted back, lie
    within the stated distance of the original (genes may differ where the shapes
    coincide): 3 % of the diagonal for supershapes, 5 % for donuts. A fit that lost the
    lobe count (m), the scale or the turn about the axis is far outside it."""
    from gielis.parallel import make_executor

    rng = np.random.default_rng(2026)
    tasks = []
    for name, count in (("0-20", 4), ("0-40", 4), ("0-60", 4), ("0-120", 4), ("0-240", 4),
                        ("donut", 5)):
        sp = space(name)
        while sum(t[0] == name for t in tasks) < count:
            g = sp.sample(rng)
            try:
                sp.shape(g).mesh(128)
            except Exception:  # noqa: BLE001  (an invalid random genome: draw another)
                continue
            tasks.append((name, g, str(tmp_path)))
    with make_executor(2) as ex:
        results = list(ex.map(_round_trip, tasks))
    far = [(r, g, f, round(d, 4)) for r, g, f, d, _ in results
           if not d <= (DONUT_ROUND_TRIP if r == "donut" else ROUND_TRIP_CHAMFER)]
    assert not far, far
    # the fit's own figure agrees with the test's (same quantity, other samples)
    for *_, d, own in results:
        assert abs(d - own) < 0.5 * max(d, own) + 2e-3


@pytest.mark.slow
def test_fit_finds_a_turned_rotated_scaled_preset():
    """The star preset turned, tilted, scaled by 37 and moved: the fit finds its lobes
    (m1 = 6, m2 = 4), its pole axis among the principal axes, and lies on it."""
    star = Supershape.from_dict({"m1": 6, "n11": 5, "n12": 10, "n13": 10,
                                 "m2": 4, "n21": 10, "n22": 10, "n23": 10})
    m = star.mesh(128)
    rot = trimesh.transformations.random_rotation_matrix(np.random.default_rng(4).random(3))
    m.apply_transform(rot)
    m.apply_scale(37.0)
    m.apply_translation([5.0, -3.0, 2.0])
    fit = fit_mesh(m, range="0-20")
    assert (fit.genome["m1"], fit.genome["m2"]) == (6, 4)
    assert fit.star_shaped and fit.radial_rms < 0.02
    placed = fit.mesh(128)
    assert _chamfer(m, placed) / np.linalg.norm(m.extents) < 0.01
    # the pole axis found is the preset's z, wherever it was turned to
    assert abs(abs(np.asarray(fit.axes)[2] @ rot[:3, 2]) - 1) < 1e-3


def test_not_star_shaped_object_is_said_so():
    """A torus seen from its centre: most rays cross the tube twice or miss it."""
    torus = trimesh.creation.torus(major_radius=10, minor_radius=3)
    fit = fit_mesh(torus, range="0-20", up="minor")
    assert not fit.star_shaped and fit.star_fraction < 0.5


def test_distance_measure_against_rays_on_the_candidates_mesh():
    """distance_to_original in closed form equals the RMS radius difference computed from
    rays cast on the candidate's own mesh (an independent path), and is 0 for the
    original at another size."""
    import gielis.aesthetics as aesthetics

    a = {"m1": 5, "n11": 3, "n12": 6, "n13": 6, "m2": 3, "n21": 4, "n22": 5, "n23": 5}
    b = dict(a, m1=6, n12=4.0)
    theta, psi, w = direction_grid(48, 24)
    dirs = directions(theta[:, None], psi[None, :])
    ra, _ = mesh_radii(Supershape.from_dict(a).mesh(256), dirs, [0, 0, 0])
    rb, _ = mesh_radii(Supershape.from_dict(b).mesh(256), dirs, [0, 0, 0])
    ref = {"kind": "radial", "radii": (2.5 * ra).tolist()}
    same = aesthetics.score(None, genome=a, measures=["distance_to_original"],
                            options={"distance_to_original": {"reference": ref}})
    other = aesthetics.score(None, genome=b, measures=["distance_to_original"],
                             options={"distance_to_original": {"reference": ref,
                                                               "max_distance": 0.5}})
    assert same["distance_to_original"] < 2e-3 and same["near_original"] == 1.0
    k = np.sum(w * rb * ra) / np.sum(w * rb * rb)
    expect = math.sqrt(np.sum(w * (k * rb - ra) ** 2) / np.sum(w * ra ** 2))
    assert other["distance_to_original"] == pytest.approx(expect, rel=0.02)
    assert other["near_original"] == float(expect <= 0.5)


@pytest.fixture(scope="module")
def star_fit(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fit")
    star = Supershape.from_dict({"m1": 6, "n11": 5, "n12": 10, "n13": 10,
                                 "m2": 4, "n21": 10, "n22": 10, "n23": 10})
    stl = folder / "star.stl"
    export_mesh(star.mesh(96), stl, size_mm=60)
    out = folder / "star.json"
    assert main(["fit", str(stl), "--up", "z", "--range", "0-20", "-o", str(out)]) == 0
    return folder, stl, out


def test_fit_command_writes_strict_json_a_sheet_and_a_command(star_fit, capsys):
    folder, stl, out = star_fit
    data = json.loads(out.read_text(), parse_constant=lambda c: pytest.fail(f"bare {c}"))
    assert data["genome"]["m1"] == 6 and data["range"] == "0-20"
    assert len(data["silhouette_iou"]) == 12 and min(data["silhouette_iou"]) > 0.8
    assert (folder / "star.png").stat().st_size > 10_000
    # the printed command makes the fitted shape (at the print size: compare proportions)
    cmd = data["command"].split()
    made = folder / "made.stl"
    assert main([*cmd[1:cmd.index("-o")], "-o", str(made)]) == 0
    own = Supershape.from_dict(data["genome"]).mesh(128).extents
    got = trimesh.load(made).extents
    assert np.allclose(got / got.max(), own / own.max(), atol=0.01)


def test_fit_refuses_bad_input_in_one_line(tmp_path, capsys):
    bad = tmp_path / "broken.stl"
    bad.write_bytes(b"solid x\nfacet normal 0 0 1\n outer loop\n vertex 0 0")
    assert main(["fit", str(bad)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "broken.stl" in err[0]
    ok = tmp_path / "ok.stl"
    export_mesh(trimesh.creation.icosphere(), ok)
    assert main(["fit", str(ok), "--up", "sideways"]) == 2
    assert "--up" in capsys.readouterr().err


def _gen0(run_dir):
    return [r["genome"] for r in RunStore(run_dir / "run.sqlite").computed()
            if r["generation"] == 0]


def test_seed_from_centres_the_first_generation_and_the_constraint_holds(star_fit, tmp_path):
    """The first population is the fitted genome and steps around it (not uniform over the
    range); with near_original required, every final shape is within the bound."""
    _, _, out = star_fit
    fitted = Fit.read(out).genome
    cfg = RunConfig(algorithm="nsga2", objectives=("radius_differential", "distance_to_original"),
                    range="0-20", pop=16, generations=3, seed=3, workers=1,
                    seed_from=str(out), require=("near_original",), near_distance=0.08)
    result = run_evolution(cfg, tmp_path / "run", best_files=0)
    gen0 = _gen0(tmp_path / "run")
    assert fitted in gen0
    sp = space("0-20")
    x = np.array([sp.to_array(g) for g in gen0])
    spread = (x - sp.to_array(fitted)).std(axis=0) / (sp.upper - sp.lower)
    assert spread.max() < 0.08  # uniform sampling would give about 0.29
    assert np.abs(np.median(x, axis=0) - sp.to_array(fitted)).max() <= 0.1 * (sp.upper.max())
    front = json.loads((result.run_dir / "summary.json").read_text())["front"]
    assert front
    for f in front:
        d = f["measures"]["distance_to_original"]
        assert f["measures"]["near_original"] == 1.0 and d <= 0.08
    # the run keeps its own copy of the fit: the gallery shows the object beside the fit
    from gielis.gallery.build import build_run_gallery

    build_run_gallery(result.run_dir, tmp_path / "site", workers=1, progress=False)
    html = (tmp_path / "site" / "index.html").read_text()
    assert "Your object and the shape fitted to it" in html
    assert (tmp_path / "site" / "img" / "original.png").stat().st_size > 5_000
