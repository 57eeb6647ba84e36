"""Test shapes for the aesthetics tests (importable: conftest puts this folder on sys.path)."""

import numpy as np
import trimesh

from gielis import Supershape

CUBE = dict(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10)
STAR = dict(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10)
HEART = dict(m1=3, n11=1.5, n12=12, n13=3, m2=0, n21=3, n22=0, n23=0)
SPHERE = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
#: Paper 001, Table I run 5 (table order m1, m2, n11.. reordered to the genome's).
RANGE20_RUN5 = dict(m1=2, n11=0.5, n12=6.7, n13=6.8, m2=8, n21=18.3, n22=10.0, n23=2.3)
RANGE20_RUN1 = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)


def supershape(genes: dict) -> trimesh.Trimesh:
    return Supershape(**genes).mesh(64)


def ellipsoid(c: float = 2.0) -> trimesh.Trimesh:
    m = trimesh.creation.icosphere(4)
    m.vertices[:, 2] *= c
    return m


def lopsided() -> trimesh.Trimesh:
    """A chiral cluster of boxes and a ball: no mirror plane, no centre of symmetry."""
    a = trimesh.creation.box(extents=(2, 0.5, 0.5)).apply_translation((0.75, 0, 0))
    b = trimesh.creation.box(extents=(0.5, 1.5, 0.5)).apply_translation((0, 0.5, 0))
    c = trimesh.creation.box(extents=(0.5, 0.5, 1.0)).apply_translation((0, 0, 0.5))
    d = trimesh.creation.icosphere(2, radius=0.4).apply_translation((1.5, 0.0, 0.6))
    return trimesh.util.concatenate([a, b, c, d])


def rotated(mesh: trimesh.Trimesh, seed: int) -> trimesh.Trimesh:
    rng = np.random.default_rng(seed)
    m = mesh.copy()
    m.apply_transform(trimesh.transformations.random_rotation_matrix(rng.random(3)))
    return m
