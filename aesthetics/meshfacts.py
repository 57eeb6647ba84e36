"""The mesh facts several measures share, computed once per mesh with one sort of its edges.

A new candidate's mesh arrives with trimesh's caches cold, and trimesh derives adjacency,
watertightness, winding and volume through separate passes (about 2-3 ms each at 8064
triangles). Here one cross product and one argsort of the directed edge keys give them
all; the result is kept in the mesh's own trimesh cache, which trimesh clears when the
vertices or faces change. What depends on the faces alone (the edge pairing) is also kept
for the last few distinct face arrays, so candidates sharing a grid share one sort.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
import trimesh
import xxhash

from gielis.shapes.geometry import edge_cross

__all__ = ["MeshFacts", "facts", "dihedral"]

_KEY = "aesthetics_mesh_facts"


@dataclass(frozen=True)
class MeshFacts:
    """Derived arrays of one mesh (see :func:`facts`)."""

    area: np.ndarray  # (F,) face areas
    normals: np.ndarray  # (F, 3) unit face normals (0 for degenerate faces)
    centers: np.ndarray  # (F, 3) face centroids
    adjacency: np.ndarray  # (E, 2) faces sharing each manifold interior edge
    shared: np.ndarray  # (E, 2) the shared edge's vertex indices
    off: np.ndarray  # (E,) the second face's vertex off the shared edge
    watertight: bool  # every edge shared by exactly two faces
    winding_consistent: bool  # each shared edge traversed once in each direction
    volume: float  # signed enclosed volume (meaningful when watertight)


def facts(mesh: trimesh.Trimesh) -> MeshFacts:
    """Return the :class:`MeshFacts` of ``mesh``, from its cache when the data is unchanged."""
    cache = mesh._cache
    cache.verify()
    got = cache.cache.get(_KEY)
    if got is None:
        got = _compute(np.asarray(mesh.vertices, dtype=np.float64),
                       np.asarray(mesh.faces, dtype=np.int64))
        cache.cache[_KEY] = got
    return got


@dataclass(frozen=True)
class _Topology:
    """What the faces alone decide.

    The edge pairing, and for each pair the second face's vertex off the shared edge (for
    the dihedral sign).
    """

    adjacency: np.ndarray
    shared: np.ndarray
    off: np.ndarray
    watertight: bool
    winding_consistent: bool


#: Topologies recently seen, by a hash of the faces. Every supershape at one resolution has
#: the same grid of faces, so a run sorts its edges once per resolution instead of once per
#: candidate (the sort is most of this module's cost).
_TOPOLOGIES: OrderedDict[tuple, _Topology] = OrderedDict()
_TOPOLOGY_CACHE_SIZE = 8


def _topology(f: np.ndarray, nv: int) -> _Topology:
    key = (nv, f.shape, xxhash.xxh3_128_digest(np.ascontiguousarray(f)))
    got = _TOPOLOGIES.get(key)
    if got is None:
        got = _edge_topology(f, nv)
        _TOPOLOGIES[key] = got
        while len(_TOPOLOGIES) > _TOPOLOGY_CACHE_SIZE:
            _TOPOLOGIES.popitem(last=False)
    else:
        _TOPOLOGIES.move_to_end(key)
    return got


def _edge_topology(f: np.ndarray, nv: int) -> _Topology:
    nf = len(f)
    a = f.reshape(-1)  # directed edges (f0,f1), (f1,f2), (f2,f0) of every face
    b = f[:, [1, 2, 0]].reshape(-1)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    key = lo * max(nv, 1) + hi
    order = np.argsort(key, kind="stable")
    ks = key[order]
    # run lengths of equal undirected keys
    starts = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    counts = np.diff(np.r_[starts, ks.size])
    watertight = bool(np.all(counts == 2))
    two = starts[counts == 2]
    e1, e2 = order[two], order[two + 1]
    adjacency = np.stack([e1 // 3, e2 // 3], axis=1)
    shared = np.stack([lo[e1], hi[e1]], axis=1)
    # consistent winding: the two faces traverse their shared edge in opposite directions
    winding = bool(np.all(a[e1] != a[e2])) or nf == 0
    # the second face's vertex off the shared edge
    fb = f[adjacency[:, 1]]
    mask = (fb != shared[:, :1]) & (fb != shared[:, 1:])
    off = fb[mask]
    if off.shape[0] != len(fb):  # a face with a repeated vertex: fall back per row
        off = np.where(mask.any(axis=1), fb[np.arange(len(fb)), mask.argmax(axis=1)], fb[:, 0])
    for arr in (adjacency, shared, off):
        arr.flags.writeable = False  # shared between meshes through the cache
    return _Topology(adjacency, shared, off, watertight, winding)


def _rows(x: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``x[idx]`` for a 2-D ``x`` and 1-D ``idx``; ``take`` is 4x faster than fancy indexing."""
    return x.take(idx, axis=0)


def _compute(v: np.ndarray, f: np.ndarray) -> MeshFacts:
    a, e1, e2, cross = edge_cross(v, f)
    norm = np.sqrt(np.einsum("ij,ij->i", cross, cross))
    area = 0.5 * norm
    with np.errstate(invalid="ignore", divide="ignore"):
        normals = np.where(norm[:, None] > 0, cross / norm[:, None], 0.0)
    centers = a + (e1 + e2) / 3.0
    volume = float(np.einsum("ij,ij->", a, cross) / 6.0)
    top = _topology(f, int(v.shape[0]))
    return MeshFacts(area, normals, centers, top.adjacency, top.shared, top.off,
                     top.watertight, top.winding_consistent, volume)


def dihedral(mf: MeshFacts, v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Signed dihedral angle in degrees per adjacency pair, positive across convex edges."""
    n0 = _rows(mf.normals, mf.adjacency[:, 0])
    n1 = _rows(mf.normals, mf.adjacency[:, 1])
    ang = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", n0, n1), -1.0, 1.0)))
    # the vertex of the second face off the shared edge lies behind the first face's plane
    # when the edge is convex
    side = np.einsum("ij,ij->i", n0, _rows(v, mf.off) - _rows(v, mf.shared[:, 0]))
    return np.where(side <= 0, ang, -ang)
