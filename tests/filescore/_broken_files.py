"""Builders for the good and broken mesh files the scoring tests feed in."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import trimesh

import gielis

#: Broken kind -> (file name, a phrase its one-line error must contain).
BROKEN = {
    "empty": ("empty.stl", "empty"),
    "truncated": ("truncated.stl", "truncated"),
    "random": ("random.ply", "could not be parsed"),
    "nan": ("nan.obj", "NaN or infinite"),
    "inf": ("inf.stl", "NaN or infinite"),
    "no_faces": ("nofaces.obj", "no faces"),
    "zero_area": ("zero.obj", "zero area"),
    "empty_scene": ("emptyscene.gltf", "no triangle mesh"),
    "unreadable": ("dangling.stl", "no such file"),
}

GOOD = ("star.stl", "cube.obj", "open.ply", "scene.glb")


def make_good(folder: Path) -> list[Path]:
    """A star (binary STL), a cube (OBJ), an open box (PLY), a two-mesh scene (GLB)."""
    folder.mkdir(parents=True, exist_ok=True)
    # the star at the size it is printed (3.5 mm as meshed: too small to print whole)
    gielis.export_mesh(gielis.preset("star").mesh(32), folder / "star.stl", size_mm=60.0)
    gielis.export_mesh(gielis.preset("cube").mesh(32), folder / "cube.obj")
    box = trimesh.creation.box()
    trimesh.Trimesh(box.vertices, box.faces[:-2]).export(folder / "open.ply")
    scene = trimesh.Scene([trimesh.creation.box(),
                           trimesh.creation.icosphere(2).apply_translation([3, 0, 0])])
    scene.export(folder / "scene.glb")
    return [folder / n for n in GOOD]


def make_broken(folder: Path) -> dict[str, Path]:
    """One file of each broken kind in :data:`BROKEN`; returns kind -> path."""
    folder.mkdir(parents=True, exist_ok=True)
    p = {k: folder / name for k, (name, _) in BROKEN.items()}
    p["empty"].write_bytes(b"")
    stl = gielis.preset("sphere").mesh(16).export(file_type="stl")
    p["truncated"].write_bytes(stl[: len(stl) // 2])
    p["random"].write_bytes(np.random.default_rng(0).bytes(4000))
    p["nan"].write_text("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
    p["inf"].write_text("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                        "vertex 1 0 inf\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n")
    p["no_faces"].write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    p["zero_area"].write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n")
    p["empty_scene"].write_text(json.dumps({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "empty"}]}))
    os.symlink(folder / "no-such-target.stl", p["unreadable"])
    return p
