"""Shared meshes and one small renderer for the render tests (creating one costs ~0.1 s)."""

from __future__ import annotations

import pytest
import trimesh

import gielis.render as render


@pytest.fixture(scope="session")
def sphere() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=4)


@pytest.fixture(scope="session")
def star() -> trimesh.Trimesh:
    from gielis import Supershape

    return Supershape(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10).mesh(48)


@pytest.fixture(scope="session")
def lump() -> trimesh.Trimesh:
    """An asymmetric closed shape: no mirror symmetry to hide a flipped image."""
    m = trimesh.creation.icosphere(subdivisions=3)
    v = m.vertices.copy()
    v[:, 0] *= 1.0 + 0.6 * (v[:, 0] > 0)
    v[:, 1] += 0.4 * v[:, 0] ** 2
    v[:, 2] *= 0.7 + 0.3 * (v[:, 1] > 0.2)
    return trimesh.Trimesh(v, m.faces, process=False)


@pytest.fixture(scope="session")
def renderer():
    with render.Renderer(size=64, views="icosphere-42") as r:
        yield r
