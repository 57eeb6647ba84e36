import os
import struct

import numpy as np
import pytest
import trimesh

from gielis import MeshError, ParameterError, export_mesh, load_mesh, preset
from gielis.shapes.io import scale_for_print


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
    with pytest.raises(ParameterError, match="size_mm"):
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


# --- real-world and hostile files (issue 12): generated corpora ------------------------

import sys  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "filescore"))
import _corpus  # noqa: E402

import gielis.shapes.readers as readers  # noqa: E402
from gielis.shapes.readers import weld  # noqa: E402


def _quiet_load(p):
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return load_mesh(p)


def test_seam_split_files_weld_watertight_in_every_format_and_scale(tmp_path):
    # 7 closed solids x 6 formats x 3 scales, every face with its own corners (and in OBJ
    # its own UV and normal): welded by position, each must read closed as a slicer sees it.
    files = _corpus.write_seamed(tmp_path)
    assert len(files) >= 120
    bad = []
    for p, n_faces in files.items():
        m = _quiet_load(p)
        if not (m.is_watertight and len(m.faces) == n_faces and m.euler_number in (0, 2)):
            bad.append(f"{p.name}: watertight={m.is_watertight} faces={len(m.faces)}")
    assert not bad, bad


def test_weld_is_relative_to_size():
    # 1e11 overflowed an absolute 1e-8 grid; 1e-9 fell into one cell: both must weld as 1.
    base = trimesh.creation.icosphere(2)
    for s in (1e-12, 1e-9, 1.0, 1e11, 1e30):
        v, f = _corpus.soup(base)
        w = weld(trimesh.Trimesh(v * s, f, process=False))
        assert len(w.vertices) == len(base.vertices), s
        assert w.is_watertight
        # the kept coordinates are the file's own, not normalised ones
        assert np.allclose(w.bounds, base.bounds * s, rtol=1e-12, atol=0)


def test_stl_variants_slicers_open_all_load(tmp_path):
    # BOM, blank lines, CRLF, upper case, several solids; binary with a "solid" header,
    # trailing bytes, a count field of 0: all must load every triangle, closed.
    files = _corpus.write_stl_variants(tmp_path)
    assert len(files) >= 70
    for p, n_faces in files.items():
        m = _quiet_load(p)
        assert len(m.faces) == n_faces and m.is_watertight, p.name


def test_binary_stl_is_decided_by_size_not_header(tmp_path):
    # A binary file whose header reads like ASCII and whose floats hold "facet" bytes.
    m = trimesh.creation.box()
    data = _corpus.binary_stl(m, b"solid facet vertex endsolid")
    assert len(data) == 84 + 50 * len(m.faces)
    (tmp_path / "b.stl").write_bytes(data)
    assert len(load_mesh(tmp_path / "b.stl").faces) == 12


def test_binary_stl_with_a_solid_facet_header_and_trailing_bytes(tmp_path):
    m = trimesh.creation.box()
    (tmp_path / "b.stl").write_bytes(_corpus.binary_stl(m, b"solid facet normal", trailing=b"x"))
    assert len(load_mesh(tmp_path / "b.stl").faces) == 12


def test_truncated_stls_say_truncated(tmp_path):
    m = trimesh.creation.icosphere(1)
    full = _corpus.binary_stl(m)
    (tmp_path / "b.stl").write_bytes(full[:-25])
    text = _corpus.ascii_stl(m)
    (tmp_path / "a.stl").write_bytes(text[: len(text) // 2])
    for name in ("a.stl", "b.stl"):
        with pytest.raises(MeshError, match="truncated"):
            load_mesh(tmp_path / name)


def test_hostile_headers_and_zip_bombs_are_refused_before_allocation(tmp_path):
    for p, phrase in _corpus.hostile(tmp_path).items():
        with pytest.raises(MeshError) as e:
            load_mesh(p)
        assert phrase in e.value.fault, (p.name, e.value.fault)
        assert "\n" not in str(e.value)


def test_zip_caps_name_the_limit(tmp_path, monkeypatch):
    p = tmp_path / "ratio.3mf"
    _corpus.zip_bomb_3mf(p, 32 * 2**20)  # under the size cap, ~1000:1
    with pytest.raises(MeshError, match=f"limit {readers.MAX_ZIP_RATIO}\\)"):
        load_mesh(p)
    # the size cap, lowered so the test need not deflate 256 MiB
    monkeypatch.setattr(readers, "MAX_UNPACKED_BYTES", 16 * 2**20)
    with pytest.raises(MeshError, match="would unpack to 32 MiB, over the 16 MiB limit"):
        load_mesh(p)
    # an honest 3MF under both caps still loads
    ok = tmp_path / "ok.3mf"
    ok.write_bytes(trimesh.creation.icosphere(2).export(file_type="3mf"))
    assert load_mesh(ok).is_watertight


def test_faults_are_named_in_plain_words(tmp_path):
    for p, phrase in _corpus.plain_reason_files(tmp_path).items():
        with pytest.raises(MeshError) as e:
            _quiet_load(p)
        assert phrase in e.value.fault, (p.name, e.value.fault)


def test_symlink_loops_and_dangling_links_are_reasons(tmp_path):
    (tmp_path / "a.stl").symlink_to(tmp_path / "b.stl")
    (tmp_path / "b.stl").symlink_to(tmp_path / "a.stl")
    (tmp_path / "self.stl").symlink_to(tmp_path / "self.stl")
    (tmp_path / "gone.stl").symlink_to(tmp_path / "nothing.stl")
    for name in ("a.stl", "self.stl"):
        with pytest.raises(MeshError, match="symlink loop"):
            load_mesh(tmp_path / name)
    with pytest.raises(MeshError, match="no such file"):
        load_mesh(tmp_path / "gone.stl")
    with pytest.raises(MeshError, match="no such file"):
        load_mesh(tmp_path / "not-a-folder.stl" / "x.stl")


@pytest.mark.parametrize("ext", ["dae", "zae"])
def test_collada_files_the_readme_lists_load(tmp_path, ext):
    m = trimesh.creation.icosphere(2)
    p = tmp_path / f"m.{ext}"
    if ext == "dae":
        p.write_bytes(m.export(file_type="dae"))
    else:
        _corpus.zipped_collada(p, m)
    back = load_mesh(p)
    assert back.is_watertight and len(back.faces) == len(m.faces)


def test_loaders_over_fuzzed_files_raise_only_mesh_errors(tmp_path):
    # Truncations and byte flips of valid STL (both kinds), OBJ, PLY (both), OFF, 3MF.
    files = _corpus.fuzzed(tmp_path, n_each=40)
    assert len(files) == 280
    loaded = refused = 0
    for p in files:
        try:
            m = _quiet_load(p)
        except MeshError as e:
            refused += 1
            assert e.fault and "\n" not in e.fault and len(e.fault) < 300, (p.name, e.fault)
        else:
            loaded += 1
            assert len(m.faces) and np.isfinite(m.vertices).all()
            assert m.faces.max() < len(m.vertices)
    assert loaded and refused  # the fuzz reaches both outcomes


@pytest.mark.parametrize("ext", ["step", "stp"])
def test_step_files_the_readme_lists_load(tmp_path, ext):
    # A CAD-style B-rep box (planes bounded by lines), meshed through cascadio.
    p = tmp_path / f"box.{ext}"
    p.write_text(_corpus.step_box(1.0, 2.0, 3.0))
    m = load_mesh(p)
    assert m.is_watertight and len(m.faces) == 12
    ext_sorted = np.sort(m.extents)
    assert np.allclose(ext_sorted / ext_sorted[0], [1, 2, 3])  # trimesh converts mm to m


def test_3mf_holds_the_stls_float32_coordinates(tmp_path, star):
    import re
    import zipfile

    path = export_mesh(star, tmp_path / "s.3mf", size_mm=60)
    model = zipfile.ZipFile(path).read("3D/3dmodel.model").decode()
    numbers = re.findall(r'<vertex x="([^"]+)" y="([^"]+)" z="([^"]+)"', model)
    written = np.array(numbers, dtype=float)
    assert len(written) == len(star.vertices)
    # each coordinate is the float32 a binary STL stores of the mesh scaled for print, in
    # at most 9 significant digits, and reads back as exactly that float32
    stored = scale_for_print(star, 60).vertices.astype(np.float32)
    assert np.array_equal(written.astype(np.float32), stored)
    stl = load_mesh(export_mesh(star, tmp_path / "s.stl", size_mm=60))
    assert np.array_equal(np.sort(written.astype(np.float32), axis=0),
                          np.sort(np.asarray(stl.vertices, dtype=np.float32), axis=0))
    mantissas = [t.split("e")[0].lstrip("-").replace(".", "").strip("0") for row in numbers
                 for t in row]
    assert max(len(m) for m in mantissas) <= 9
