"""Shapes and a renderer shared by the aesthetics tests."""

import os
import sys

import pytest
import trimesh

import gielis.render as render
from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE

# pytest runs with --import-mode=importlib: put this folder on the path for the helpers
sys.path.insert(0, os.path.dirname(__file__))

from aesthetics_testshapes import (  # noqa: E402
    CUBE,
    HEART,
    STAR,
    ellipsoid,
    lopsided,
    supershape,
)


@pytest.fixture(scope="session")
def shapes() -> dict[str, trimesh.Trimesh]:
    return {"sphere": trimesh.creation.icosphere(4), "ellipsoid": ellipsoid(2.0),
            "cube": supershape(CUBE), "box": trimesh.creation.box(), "star": supershape(STAR),
            "heart": supershape(HEART), "lopsided": lopsided()}


@pytest.fixture(scope="session")
def renderer():
    # the installed package (never the folder `render`), and no skip: a renderer that fails
    # to start is a failure of every test that needs it, shown with its error
    return render.get_renderer(VIEW_SIZE, VIEW_SET)  # what score() renders with


@pytest.fixture(scope="session")
def views(shapes, renderer):
    return {name: renderer.render(m) for name, m in shapes.items()}
