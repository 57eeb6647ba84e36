import os
import struct

import numpy as np
import pytest
import trimesh

from gielis import MeshError, ParameterError, export_mesh, load_mesh, preset


@pytest.fixture(scope="module")
def star():
    return preset("star").mesh(24)


def _same_surface(a, b, tol=1e-5):
    """Same vertex set (order-free) and same face count."""
    va = np.unique(np.round(a.vertices / tol).astype(np.int64), axis=0)
    vb = np.unique(np.round(b.vertices / tol).astype(np.int64), axis=0)
    return len(a.faces) == len(b.faces) and va.shape == vb.shape and np.all(
        np.abs(va - vb) <= 1)


@pytest.mark.parametrize("ext", ["stl", "3mf", "obj", "ply", "dxf"])
def test_export_then_load_round_trips(tmp_path, star, ext):
    path = export_mesh(star, tmp_path / f"star.{ext}")
    back = load_mesh(path)
    assert back.is_watertight and back.euler_number == 2
    assert back.volume == pytest.approx(star.volume, rel=1e-5)
    # float32 formats (STL) keep about 7 digits
    assert _same_surface(back, star, tol=1e-4)


def test_stl_is_binary(tmp_path, star):
    path = export_mesh(star, tmp_path / "s.stl")
    data = path.read_bytes()
    n = struct.unpack("<I", data[80:84])[0]
    assert n == len(star.faces) and len(data) == 84 + 50 * n


def test_size_mm_scales_the_longest_side_and_sits_on_the_plate(tmp_path, star):
    back = load_mesh(export_mesh(star, tmp_path / "s.3mf", size_mm=80))
    assert back.extents.max() == pytest.approx(80, rel=1e-6)
    assert back.bounds[0, 2] == pytest.approx(0, abs=1e-6)
    with pytest.raises(ParameterError, match="size-mm"):
        export_mesh(star, tmp_path / "x.stl", size_mm=-1)


def test_unknown_format(tmp_path, star):
    with pytest.raises(ParameterError, match="unknown output format"):
        export_mesh(star, tmp_path / "s.xyz")


def test_scene_is_flattened(tmp_path):
    scene = trimesh.Scene([trimesh.creation.box(), trimesh.creation.icosphere().apply_translation(
        [3, 0, 0])])
    path = tmp_path / "scene.glb"
    scene.export(path)
    m = load_mesh(path)
    assert len(m.faces) == 12 + 1280


def _ascii_stl(vertices):
    lines = ["solid t"]
    for tri in vertices:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += [f"vertex {x} {y} {z}" for x, y, z in tri]
        lines += ["endloop", "endfacet"]
    return "\n".join(lines + ["endsolid t"]) + "\n"


@pytest.mark.parametrize("name,content,fault", [
    ("empty.stl", b"", "empty"),
    ("garbage.stl", bytes(np.random.default_rng(0).integers(0, 256, 3000, dtype=np.uint8)),
     "not a valid STL"),
    ("short.stl", b"\x00" * 40, "truncated"),
    ("nofaces.stl", b"\x00" * 80 + struct.pack("<I", 0), "no faces"),
    ("nan.stl", _ascii_stl([[(0, 0, 0), (1, 0, 0), ("nan", 1, 0)]]).encode(), "NaN"),
    ("garbage.obj", b"this is not\x00 an obj file\n\xff\xfe", ""),
    ("garbage.ply", b"ply\nformat nonsense\n", ""),
])
def test_broken_files_name_the_file_and_fault(tmp_path, name, content, fault):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(MeshError) as e:
        load_mesh(path)
    assert str(path) in str(e.value)
    assert fault in e.value.fault
    assert "\n" not in str(e.value)


def test_truncated_binary_stl(tmp_path, star):
    path = export_mesh(star, tmp_path / "t.stl")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(MeshError, match="truncated"):
        load_mesh(path)


def test_pipe_is_refused_not_read_forever(tmp_path):
    fifo = tmp_path / "pipe.stl"
    os.mkfifo(fifo)
    with pytest.raises(MeshError, match="not a regular file"):
        load_mesh(fifo)


def test_point_cloud_has_no_faces(tmp_path):
    path = tmp_path / "points.ply"
    trimesh.PointCloud(np.random.default_rng(1).random((50, 3))).export(path)
    with pytest.raises(MeshError, match="no faces"):
        load_mesh(path)


def test_missing_and_folder(tmp_path):
    with pytest.raises(MeshError, match="no such file"):
        load_mesh(tmp_path / "nope.stl")
    with pytest.raises(MeshError, match="folder"):
        load_mesh(tmp_path)
