import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from gielis import GENES, InvalidShape, ParameterError, Supershape, preset, space


def _direct_vertices(genome, u, v):
    """Paper 001 eq. 2-4 evaluated independently, point by point."""
    def r(t, m, n1, n2, n3):
        return (abs(np.cos(m * t / 4)) ** n2 + abs(np.sin(m * t / 4)) ** n3) ** (-1 / n1)
    g = genome
    pts = []
    for j in range(1, v):
        phi = -np.pi / 2 + np.pi * j / v
        for i in range(u):
            th = -np.pi + 2 * np.pi * i / u
            r1 = r(th, g["m1"], g["n11"], g["n12"], g["n13"])
            r2 = r(phi, g["m2"], g["n21"], g["n22"], g["n23"])
            pts.append([r1 * np.cos(th) * r2 * np.cos(phi), r1 * np.sin(th) * r2 * np.cos(phi),
                        r2 * np.sin(phi)])
    return np.array(pts)


@pytest.mark.parametrize("res", [3, 8, 33, 64])
def test_counts_follow_the_grid(res):
    m = preset("star").mesh(res)
    assert len(m.vertices) == res * (res - 1) + 2
    assert len(m.faces) == 2 * res * (res - 1)
    assert m.euler_number == 2
    assert m.is_watertight and m.is_winding_consistent


def test_sphere_preset_has_radius_one_everywhere():
    m = preset("sphere").mesh(48)
    assert np.allclose(np.linalg.norm(m.vertices, axis=1), 1.0, atol=1e-12)


def test_normals_point_outward():
    for name in ("sphere", "star", "cube", "heart", "range60-run4"):
        m = preset(name).mesh(32)
        assert m.volume > 0
        # Star-shaped from the origin: each face's normal has a positive radial component.
        radial = np.einsum("ij,ij->i", m.face_normals, m.triangles_center)
        assert np.mean(radial > 0) > 0.99, name


def test_seam_and_poles_weld():
    m = preset("range20-run1").mesh(40)
    welded = m.copy()
    welded.merge_vertices(digits_vertex=10)
    assert len(welded.vertices) == len(m.vertices)  # no duplicated seam column
    south, north = m.vertices[-2], m.vertices[-1]
    assert south[0] == south[1] == 0.0 and north[0] == north[1] == 0.0
    assert south[2] < 0 < north[2]
    # each pole is shared by all U triangles of its fan
    assert np.sum(np.any(m.faces == len(m.vertices) - 1, axis=1)) == 40
    assert np.sum(np.any(m.faces == len(m.vertices) - 2, axis=1)) == 40


@pytest.mark.parametrize("name", ["range20-run3", "range60-run4", "range120-run2", "heart"])
def test_preset_radii_match_an_independent_evaluation(name):
    s = preset(name)
    res = 24
    got = s.mesh(res).vertices[:-2]
    want = _direct_vertices(s.genome, res, res)
    assert np.allclose(got, want, rtol=1e-9, atol=1e-12)


def test_bad_genes_are_parameter_errors():
    g = preset("star").genome
    with pytest.raises(ParameterError, match="n11=0"):
        Supershape(**{**g, "n11": 0})
    with pytest.raises(ParameterError, match="m2"):
        Supershape(**{**g, "m2": -1})
    with pytest.raises(ParameterError, match="not a number"):
        Supershape(**{**g, "m1": "abc"})
    with pytest.raises(ParameterError, match="unknown gene 'q'"):
        Supershape.from_dict({**g, "q": 1})


def test_absurd_radii_are_invalid_shapes_with_a_reason():
    with pytest.raises(InvalidShape) as e:
        Supershape(1, 0.1, 240, 240, 1, 0.1, 240, 240).mesh(32)
    assert "radii" in e.value.reason
    assert e.value.genome["n11"] == 0.1


_space240 = space("0-240")


@st.composite
def genomes_0_240(draw):
    vals = {}
    for g in _space240.genes:
        if g.integer:
            vals[g.name] = draw(st.integers(int(g.low), int(g.high)))
        else:
            x = draw(st.floats(g.low, g.high, allow_nan=False))
            vals[g.name] = round(x, 1) if draw(st.booleans()) else x
    return vals


@pytest.mark.slow
@settings(max_examples=2000, deadline=None)
@given(genome=genomes_0_240())
def test_every_genome_in_0_240_meshes_cleanly_or_is_invalid(genome):
    assert set(genome) == set(GENES)
    try:
        m = Supershape(**genome).mesh(16)
    except InvalidShape as e:
        assert e.reason
        return
    assert isinstance(m, trimesh.Trimesh)
    assert np.all(np.isfinite(m.vertices))
    assert m.is_watertight and m.is_winding_consistent
    assert m.euler_number == 2
    assert m.volume > 0
