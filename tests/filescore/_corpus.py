"""Generated real-world-like and hostile mesh files, hundreds made cheaply in a test.

Every builder writes into a folder and returns what it wrote, with what a correct reader
must make of each file (an independent expectation, not what gielis produced).
"""

from __future__ import annotations

import io
import itertools
import json
import struct
import zipfile
from pathlib import Path

import numpy as np
import trimesh

# --- closed solids, the way exporters write them ---------------------------------------


def solids() -> dict[str, trimesh.Trimesh]:
    """Closed, consistently wound meshes of several kinds (all watertight by construction)."""
    return {
        "ico1": trimesh.creation.icosphere(1), "ico3": trimesh.creation.icosphere(3),
        "box": trimesh.creation.box((1, 2, 3)), "capsule": trimesh.creation.capsule(1, 0.4),
        "cyl": trimesh.creation.cylinder(0.5, 2, sections=24),
        "torus": trimesh.creation.torus(1.0, 0.3, major_sections=24, minor_sections=12),
        "uvsphere": trimesh.creation.uv_sphere(1, count=(16, 16)),
    }


def soup(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Every face with its own three corners: what STL and seam-split exporters write."""
    v = np.asarray(mesh.vertices)[np.asarray(mesh.faces)].reshape(-1, 3)
    return v, np.arange(len(v)).reshape(-1, 3)


def write_obj_with_seams(path: Path, mesh: trimesh.Trimesh) -> None:
    """OBJ with a UV and a normal per face corner, so no two faces share an index."""
    v, f = soup(mesh)
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in v.tolist()]
    lines += [f"vt {i % 7 / 7:.3f} {i % 5 / 5:.3f}" for i in range(len(v))]
    n = np.repeat(mesh.face_normals, 3, axis=0)
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in n]
    lines += [f"f {a + 1}/{a + 1}/{a + 1} {b + 1}/{b + 1}/{b + 1} {c + 1}/{c + 1}/{c + 1}"
              for a, b, c in f]
    path.write_text("\n".join(lines) + "\n")


def write_seamed(folder: Path, scales=(1.0, 1e-9, 1e30)) -> dict[Path, int]:
    """Seam-split solids in OBJ, PLY, OFF, GLB, ASCII and binary STL at several scales.

    Returns each path with the face count of its closed solid (all must read watertight).
    """
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for name, m in solids().items():
        for s in scales:
            ms = m.copy()
            ms.apply_scale(s)
            v, f = soup(ms)
            sm = trimesh.Trimesh(v, f, process=False)
            stem = folder / f"{name}-{s:g}"
            write_obj_with_seams(stem.with_suffix(".obj"), ms)
            for ext in ("ply", "glb", "stl"):
                sm.export(stem.with_suffix("." + ext))
            # trimesh's OFF writer rounds to 1e-8 absolute: write the digits by hand
            stem.with_suffix(".off").write_text(
                f"OFF\n{len(v)} {len(f)} 0\n"
                + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
                + "".join(f"3 {a} {b} {c}\n" for a, b, c in f.tolist()))
            stem.with_name(stem.name + "-ascii.stl").write_bytes(
                sm.export(file_type="stl_ascii").encode())
            for p in [*(stem.with_suffix("." + e) for e in ("obj", "ply", "off", "glb",
                                                              "stl")),
                      stem.with_name(stem.name + "-ascii.stl")]:
                out[p] = len(m.faces)
    return out


# --- STL as exporters and slicers see it ----------------------------------------------


def binary_stl(mesh: trimesh.Trimesh, header: bytes = b"gielis test", count: int | None = None,
               trailing: bytes = b"") -> bytes:
    """A binary STL written by hand (independent of trimesh's writer)."""
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)].astype("<f4")
    rec = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    rec["n"] = mesh.face_normals
    rec["v"] = tri
    n = len(tri) if count is None else count
    return header.ljust(80, b" ")[:80] + struct.pack("<I", n) + rec.tobytes() + trailing


def ascii_stl(mesh: trimesh.Trimesh, *, prefix: bytes = b"", newline: bytes = b"\n",
              upper: bool = False, solids: int = 1) -> bytes:
    """An ASCII STL written by hand, optionally split into several ``solid`` blocks."""
    tri = np.asarray(mesh.vertices)[np.asarray(mesh.faces)].tolist()
    parts = np.array_split(np.arange(len(tri)), solids)
    lines = []
    for k, idx in enumerate(parts):
        lines.append(f"solid part{k}")
        for t in idx:
            lines += ["  facet normal 0 0 0", "    outer loop"]
            lines += [f"      vertex {x!r} {y!r} {z!r}" for x, y, z in tri[t]]
            lines += ["    endloop", "  endfacet"]
        lines.append(f"endsolid part{k}")
    text = "\n".join(lines) + "\n"
    if upper:
        text = text.upper()
    return prefix + text.encode().replace(b"\n", newline)


def write_stl_variants(folder: Path) -> dict[Path, int]:
    """STLs that slicers open: odd headers, BOMs, blank lines, trailing bytes, count 0."""
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    for name, m in solids().items():
        nf = len(m.faces)
        variants = {
            "solid-header": binary_stl(m, b"solid exported by some CAD"),
            "solid-header-trailing": binary_stl(m, b"solid x", trailing=b"\0" * 17),
            "trailing": binary_stl(m, trailing=b"extra bytes at the end"),
            "count0": binary_stl(m, count=0),
            "count0-solid": binary_stl(m, b"solid zero", count=0),
            "bom": ascii_stl(m, prefix=b"\xef\xbb\xbf"),
            "blank-lines": ascii_stl(m, prefix=b"\n\n  \t"),
            "crlf": ascii_stl(m, newline=b"\r\n"),
            "upper": ascii_stl(m, upper=True),
            "multi-solid": ascii_stl(m, solids=3),
            "bom-crlf": ascii_stl(m, prefix=b"\xef\xbb\xbf\r\n", newline=b"\r\n"),
        }
        for k, data in variants.items():
            p = folder / f"{name}-{k}.stl"
            p.write_bytes(data)
            out[p] = nf
    return out


# --- hostile and broken ---------------------------------------------------------------


def zip_bomb_3mf(path: Path, unpacked: int = 1 << 30) -> None:
    """A valid-looking 3MF whose model member inflates to ``unpacked`` bytes of spaces."""
    model = (b'<?xml version="1.0" encoding="UTF-8"?>\n<model unit="millimeter" '
             b'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">'
             b"<resources><object id=\"1\" type=\"model\"><mesh><vertices>")
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        z.writestr("[Content_Types].xml", '<?xml version="1.0"?><Types/>')
        z.writestr("_rels/.rels", '<?xml version="1.0"?><Relationships/>')
        with z.open("3D/3dmodel.model", "w", force_zip64=True) as f:
            f.write(model)
            chunk = b" " * (1 << 22)
            left = unpacked
            while left > 0:
                f.write(chunk[:left])
                left -= len(chunk)


def zip_bomb_zae(path: Path, unpacked: int = 1 << 30) -> None:
    """A ZAE (zipped COLLADA) whose document inflates to ``unpacked`` bytes."""
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as z:
        with z.open("model.dae", "w", force_zip64=True) as f:
            chunk = b" " * (1 << 22)
            left = unpacked
            while left > 0:
                f.write(chunk[:left])
                left -= len(chunk)


def hostile(folder: Path) -> dict[Path, str]:
    """Files over a resource limit or lying in their headers -> a phrase of the reason."""
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    # Small bombs (32 MiB of spaces, ~1000:1) are caught by their ratio; one over the size
    # cap itself is built where a test needs it (it takes seconds to deflate).
    zip_bomb_3mf(folder / "bomb.3mf", 1 << 25)
    out[folder / "bomb.3mf"] = "zip bomb"
    zip_bomb_zae(folder / "bomb.zae", 1 << 25)
    out[folder / "bomb.zae"] = "zip bomb"
    ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" \
          b"property float x\nproperty float y\nproperty float z\nelement face 1\n" \
          b"property list uchar int vertex_indices\nend_header\n" + b"\0" * 100
    (folder / "huge-count.ply").write_bytes(ply)
    out[folder / "huge-count.ply"] = "declares 4000000000 vertex"
    (folder / "huge-count-ascii.ply").write_bytes(ply.replace(b"binary_little_endian",
                                                              b"ascii"))
    out[folder / "huge-count-ascii.ply"] = "more than its"
    (folder / "huge.off").write_text("OFF\n900000000 900000000 0\n0 0 0\n")
    out[folder / "huge.off"] = "declares 900000000 vertices"
    (folder / "huge-count.stl").write_bytes(b"\0" * 80 + struct.pack("<I", 2**31) + b"\0" * 50)
    out[folder / "huge-count.stl"] = "claims"
    glb = trimesh.creation.box().export(file_type="glb")
    jlen = struct.unpack("<I", glb[12:16])[0]
    doc = json.loads(glb[20:20 + jlen])
    doc["accessors"][0]["count"] = 10**12
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    rest = glb[20 + jlen:]  # the BIN chunk, as it was
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + rest
    (folder / "huge-accessor.glb").write_bytes(b"glTF" + struct.pack("<II", 2, 12 + len(body))
                                               + body)
    out[folder / "huge-accessor.glb"] = "accessor"
    return out


def plain_reason_files(folder: Path) -> dict[Path, str]:
    """Files whose fault must be named in plain words -> a phrase the reason must hold."""
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    strips = (b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
              b"property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
              b"end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n")
    (folder / "strips.ply").write_bytes(strips)
    out[folder / "strips.ply"] = "triangle strips"
    (folder / "past-end.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")
    out[folder / "past-end.obj"] = "past the vertex count"
    (folder / "past-end.off").write_text("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n")
    out[folder / "past-end.off"] = "past the vertex count"
    full = ascii_stl(trimesh.creation.icosphere(1))
    (folder / "cut-ascii.stl").write_bytes(full[: len(full) * 2 // 3])
    out[folder / "cut-ascii.stl"] = "truncated"
    return out


def fuzzed(folder: Path, n_each: int = 40, seed: int = 0) -> list[Path]:
    """Truncations and byte flips of valid STL (both kinds), OBJ, PLY, OFF and 3MF files."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    m = trimesh.creation.icosphere(1)
    seeds = {"stl": binary_stl(m), "astl.stl": ascii_stl(m),
             "obj": m.export(file_type="obj").encode(), "ply": m.export(file_type="ply"),
             "aply.ply": m.export(file_type="ply", encoding="ascii"),
             "off": m.export(file_type="off").encode(), "3mf": m.export(file_type="3mf")}
    out = []
    for kind, data in seeds.items():
        ext = kind.rsplit(".", 1)[-1]
        base = kind.split(".")[0]
        for i in range(n_each):
            b = bytearray(data)
            if i % 2 == 0:
                b = b[: int(rng.integers(1, len(b)))]
            else:
                for _ in range(int(rng.integers(1, 12))):
                    b[int(rng.integers(0, len(b)))] = int(rng.integers(0, 256))
            p = folder / f"{base}-{i:03d}.{ext}"
            p.write_bytes(bytes(b))
            out.append(p)
    return out


def zipped_collada(path: Path, mesh: trimesh.Trimesh) -> None:
    """A ZAE: a COLLADA document in a zip."""
    data = mesh.export(file_type="dae")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        z.writestr("model.dae", data)
    path.write_bytes(buf.getvalue())


_STEP_HEAD = """ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('box.step','2026-01-01T00:00:00',(''),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));
ENDSEC;
DATA;
"""

_STEP_CONTEXT = [
    "( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )",
    "( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )",
    "( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )",
    "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),#{u},'distance_accuracy_value','')",
    "( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{unc})) "
    "GLOBAL_UNIT_ASSIGNED_CONTEXT((#{u},#{a},#{s})) REPRESENTATION_CONTEXT('ctx','3D') )",
]


def step_box(sx: float = 1.0, sy: float = 2.0, sz: float = 3.0) -> str:
    """A STEP (AP214) box as CAD exports it: planes bounded by lines, a closed shell."""
    ents: list[str] = []

    def add(text: str) -> str:
        ents.append(text)
        return f"#{len(ents)}"

    def direction(d) -> str:
        x, y, z = (float(v) for v in d)
        return add(f"DIRECTION('',({x!r},{y!r},{z!r}))")

    pts = {}
    for c in itertools.product((0, 1), repeat=3):
        cp = add(f"CARTESIAN_POINT('',({c[0] * sx!r},{c[1] * sy!r},{c[2] * sz!r}))")
        pts[c] = (cp, add(f"VERTEX_POINT('',{cp})"))
    edges: dict = {}

    def oriented(a, b) -> str:
        key = tuple(sorted((a, b)))
        if key not in edges:
            vec = add(f"VECTOR('',{direction(np.subtract(key[1], key[0]))},1.)")
            line = add(f"LINE('',{pts[key[0]][0]},{vec})")
            edges[key] = add(f"EDGE_CURVE('',{pts[key[0]][1]},{pts[key[1]][1]},{line},.T.)")
        sense = ".T." if (a, b) == key else ".F."
        return add(f"ORIENTED_EDGE('',*,*,{edges[key]},{sense})")

    around = {(0, 0): 0, (1, 0): 1, (1, 1): 2, (0, 1): 3}
    faces = []
    for axis, side in itertools.product(range(3), (0, 1)):
        o = [a for a in range(3) if a != axis]
        ring = sorted((c for c in pts if c[axis] == side),
                      key=lambda c, o=o: around[(c[o[0]], c[o[1]])])
        n = np.zeros(3)
        n[axis] = 1.0 if side else -1.0
        q = np.array(ring, float)
        if np.dot(np.cross(q[1] - q[0], q[2] - q[0]), n) < 0:
            ring = ring[::-1]  # counter-clockwise seen from outside
        oes = ",".join(oriented(ring[i], ring[(i + 1) % 4]) for i in range(4))
        loop = add(f"EDGE_LOOP('',({oes}))")
        bound = add(f"FACE_OUTER_BOUND('',{loop},.T.)")
        x = np.zeros(3)
        x[o[0]] = 1.0
        place = add(f"AXIS2_PLACEMENT_3D('',{pts[ring[0]][0]},{direction(n)},{direction(x)})")
        plane = add(f"PLANE('',{place})")
        faces.append(add(f"ADVANCED_FACE('',({bound}),{plane},.T.)"))
    shell = add(f"CLOSED_SHELL('',({','.join(faces)}))")
    solid = add(f"MANIFOLD_SOLID_BREP('box',{shell})")
    u = add("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )")
    a = add("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )")
    s_ = add("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )")
    unc = add(f"UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),{u},"
              "'distance_accuracy_value','')")
    ctx = add(f"( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT("
              f"({unc})) GLOBAL_UNIT_ASSIGNED_CONTEXT(({u},{a},{s_})) "
              "REPRESENTATION_CONTEXT('ctx','3D') )")
    origin = add("CARTESIAN_POINT('',(0.,0.,0.))")
    ax = add(f"AXIS2_PLACEMENT_3D('',{origin},{direction((0, 0, 1))},{direction((1, 0, 0))})")
    rep = add(f"ADVANCED_BREP_SHAPE_REPRESENTATION('',({solid},{ax}),{ctx})")
    app = add("APPLICATION_CONTEXT('automotive design')")
    pc = add(f"PRODUCT_CONTEXT('',{app},'mechanical')")
    prod = add(f"PRODUCT('box','box','',({pc}))")
    pdf = add(f"PRODUCT_DEFINITION_FORMATION('','',{prod})")
    pdc = add(f"PRODUCT_DEFINITION_CONTEXT('part definition',{app},'design')")
    pd = add(f"PRODUCT_DEFINITION('design','',{pdf},{pdc})")
    pds = add(f"PRODUCT_DEFINITION_SHAPE('','',{pd})")
    add(f"SHAPE_DEFINITION_REPRESENTATION({pds},{rep})")
    body = "".join(f"#{i + 1}={e};\n" for i, e in enumerate(ents))
    return _STEP_HEAD + body + "ENDSEC;\nEND-ISO-10303-21;\n"
