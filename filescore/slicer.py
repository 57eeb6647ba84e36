"""PrusaSlicer as the judge of a print: a thin wrapper around its command line.

``prusa-slicer --export-gcode`` (Debian's package ``prusa-slicer``, 2.5) slices without a
display and either writes G-code, whose comments hold the filament used and the estimated
print time, or refuses with a plain message ("There is an object with no extrusions in the
first layer."). :func:`slice_mesh` runs it on one mesh, in millimetres, as it stands on the
plate, with the profile shipped here (:data:`PROFILE`: 0.4 mm nozzle, 0.2 mm layers, PLA,
15 % gyroid infill, no skirt or brim; a user's own ``.ini`` is loaded after it and wins),
and returns what it said as a dict:

- ``ok`` (sliced), ``message`` (the slicer's own words: its refusal, or its warnings);
- ``filament_cm3``, ``filament_g``, ``minutes`` (the estimated print time);
- ``support_cm3`` (the filament laid as support material, 0 with supports off);
- ``mesh_cm3`` and ``extruded_ratio``: the filament laid for the part itself (supports
  excluded) over the mesh's volume, which shows features the slicer drops (walls thinner
  than a line) or fills solid;
- ``seconds`` (the slice's wall time), ``cached`` (read from the cache, not sliced).

A result is cached by the hash of the mesh, the profile and the options, so the same shape
is sliced once (:func:`cache_dir`). :func:`slice_for_print` slices a mesh in the orientation
and at the size its print checks chose (:func:`gielis.aesthetics.printability.as_printed`);
:func:`slice_meshes` slices many in the worker pool (:mod:`gielis.parallel`). A slicer that
runs past ``timeout`` is stopped with all its processes. A missing slicer raises
:class:`SlicerMissing`, whose message names the Debian package.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np
import trimesh

from gielis.parallel import make_executor
from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import GielisError, ParameterError
from gielis.shapes.jsonfile import dumps

__all__ = ["PROFILE", "SLICER", "DEBIAN_PACKAGE", "TIMEOUT_S", "SlicerMissing", "find_slicer",
           "slice_mesh", "slice_for_print", "slice_meshes", "slice_files", "cache_dir",
           "card_fields",
           "card_text"]

#: The profile shipped with gielis (0.4 mm nozzle, 0.2 mm layers, PLA).
PROFILE = Path(__file__).with_name("profiles") / "gielis-pla-0.4.ini"
#: The slicer's command; ``GIELIS_SLICER`` in the environment names another.
SLICER = "prusa-slicer"
#: The Debian package that installs it.
DEBIAN_PACKAGE = "prusa-slicer"
#: Seconds a slice may take before it is stopped (a 60 mm shape takes 1-10 s).
TIMEOUT_S = 300.0
#: Filament diameter of :data:`PROFILE`, mm, for support volumes read from the G-code.
_FILAMENT_MM = 1.75
#: Bumped when the result's meaning changes, so older cache entries are not read.
_CACHE_VERSION = 2  # 2: support filament counts extruding moves only (not unretracts)


class SlicerMissing(GielisError):
    """The slicer's command is not installed (the message names the Debian package)."""


def find_slicer(executable: str | None = None) -> str:
    """Return the path of the slicer's command.

    Parameters
    ----------
    executable : str, optional
        A command name or path; default ``$GIELIS_SLICER`` or :data:`SLICER`.

    Raises
    ------
    SlicerMissing
        When it is not found.
    """
    name = executable or os.environ.get("GIELIS_SLICER") or SLICER
    path = shutil.which(name)
    if path is None:
        raise SlicerMissing(f"the slicer {name!r} is not installed: install the Debian "
                            f"package {DEBIAN_PACKAGE} (apt-get install {DEBIAN_PACKAGE})")
    return path


def cache_dir() -> Path:
    """Folder of cached slice results: ``$GIELIS_SLICER_CACHE``, else ``~/.cache/gielis/slicer``.

    ``$XDG_CACHE_HOME`` replaces ``~/.cache`` where it is set.
    """
    env = os.environ.get("GIELIS_SLICER_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "gielis" / "slicer"


def _options(supports: bool, infill: float | None) -> list[str]:
    opts = ["--support-material"] if supports else []
    if infill is not None:
        if not 0 <= infill <= 1:
            raise ParameterError(f"infill={infill} must be a fraction in [0, 1]")
        # Only rectilinear infill is allowed at 100 % by PrusaSlicer.
        opts += ["--fill-density", f"{infill * 100:g}%"]
        if infill >= 1:
            opts += ["--fill-pattern", "rectilinear"]
    return opts


def _key(mesh: trimesh.Trimesh, profiles: list[Path], opts: list[str], slicer: str) -> str:
    h = hashlib.sha256()
    h.update(f"v{_CACHE_VERSION}|{Path(slicer).name}|{' '.join(opts)}".encode())
    for p in profiles:
        h.update(p.read_bytes())
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    return h.hexdigest()


def slice_mesh(mesh: trimesh.Trimesh, *, profile: str | Path | None = None,
               supports: bool = False, infill: float | None = None,
               timeout: float = TIMEOUT_S, cache: bool | str | Path = True,
               executable: str | None = None) -> dict:
    """Slice ``mesh`` (millimetres, as it stands) with PrusaSlicer; say what it said.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The part in mm, in the orientation it is printed in (the slicer puts it on the
        plate, centred, as it stands).
    profile : str or Path, optional
        A PrusaSlicer ``.ini`` loaded after :data:`PROFILE`; its settings win.
    supports : bool
        Turn on automatic supports (then ``support_cm3`` is what they take).
    infill : float, optional
        Infill density (0-1) instead of the profile's; 1 slices solid (rectilinear).
    timeout : float
        Seconds before the slicer is stopped; the result then says so (``ok`` False).
    cache : bool or path
        True reads and writes :func:`cache_dir`; a path uses that folder; False slices.
    executable : str, optional
        The slicer's command (default :func:`find_slicer`'s).

    Returns
    -------
    dict
        See the module's docstring.

    Raises
    ------
    SlicerMissing
        When the slicer is not installed.
    ParameterError
        For a profile that is not a readable file, or a bad ``infill`` or ``timeout``.
    """
    slicer = find_slicer(executable)
    profiles = [PROFILE]
    if profile is not None:
        p = Path(profile)
        if not p.is_file():
            raise ParameterError(f"slicer profile {str(p)!r} is not a file: give a "
                                 "PrusaSlicer .ini")
        profiles.append(p)
    if not (timeout > 0):
        raise ParameterError(f"timeout={timeout} must be a positive number of seconds")
    opts = _options(supports, infill)
    key = _key(mesh, profiles, opts, slicer)
    folder = None if cache is False else (cache_dir() if cache is True else Path(cache))
    hit = folder / f"{key}.json" if folder is not None else None
    if hit is not None and hit.is_file():
        try:
            return {**_from_cache(json.loads(hit.read_text(encoding="utf-8"))),
                    "cached": True}
        except (ValueError, OSError):
            pass  # a damaged entry is sliced again and rewritten
    result = _run(mesh, slicer, profiles, opts, timeout)
    result["supports"] = bool(supports)
    result["profile"] = str(profiles[-1])
    if hit is not None and not result.get("timed_out"):
        atomic_write(hit, dumps(_strict(result)) + "\n")
    return {**result, "cached": False}


def _run(mesh, slicer: str, profiles: list[Path], opts: list[str], timeout: float) -> dict:
    vol = float(mesh.volume) / 1000.0 if mesh.is_watertight else math.nan
    base = {"ok": False, "message": "", "filament_cm3": math.nan, "filament_g": math.nan,
            "minutes": math.nan, "support_cm3": math.nan, "mesh_cm3": vol,
            "extruded_ratio": math.nan, "seconds": 0.0, "timed_out": False}
    with tempfile.TemporaryDirectory(prefix="gielis-slice-") as tmp:
        stl, gcode = Path(tmp) / "part.stl", Path(tmp) / "part.gcode"
        mesh.export(stl, file_type="stl")
        cmd = [slicer, *(a for p in profiles for a in ("--load", str(p))), *opts,
               "--export-gcode", "--output", str(gcode), str(stl)]
        t0 = time.perf_counter()
        # Its own session, so a timeout stops the slicer and anything it started.
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True,
                                cwd=tmp, env={**os.environ, "LC_ALL": "C"})
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            _kill(proc)
            base.update(seconds=time.perf_counter() - t0, timed_out=True,
                        message=f"the slicer ran past the {timeout:g} s timeout and was "
                        "stopped")
            return base
        base["seconds"] = time.perf_counter() - t0
        said = _said(out.decode("utf-8", "replace"))
        if proc.returncode != 0 or not gcode.is_file():
            base["message"] = said or f"the slicer exited with status {proc.returncode}"
            return base
        base.update(_read_gcode(gcode.read_text(encoding="utf-8", errors="replace")))
    base["ok"] = True
    base["message"] = said
    part = base["filament_cm3"] - base["support_cm3"]
    if vol > 0 and math.isfinite(part):
        base["extruded_ratio"] = part / vol
    return base


def _kill(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.communicate()


#: Output lines that are progress or logging, not what the slicer says about the print.
_NOISE = re.compile(r"^\s*(\d+ => |\[\d{4}-\d\d-\d\d |Slicing result exported|"
                    r"Object name:|Make sure the object is printable|$)"
                    r"|^[-\d\s]+$")  # (a polygon the slicer dumps as numbers)


def _said(text: str) -> str:
    """Return the slicer's own sentences about the print as one line (no progress, no log)."""
    lines = [ln.strip() for ln in text.splitlines() if not _NOISE.match(ln)]
    return " ".join(dict.fromkeys(lines))[:500]


_TIME = re.compile(r"(?:(\d+)d\s*)?(?:(\d+)h\s*)?(?:(\d+)m\s*)?(?:(\d+)s)?")


def _minutes(text: str) -> float:
    m = _TIME.fullmatch(text.strip())
    if not m or not any(m.groups()):
        return math.nan
    d, h, mi, s = (int(x or 0) for x in m.groups())
    return d * 1440 + h * 60 + mi + s / 60


def _read_gcode(text: str) -> dict:
    """Filament, time and support filament from PrusaSlicer's G-code."""
    def value(name: str) -> str | None:
        m = re.search(rf"^; {re.escape(name)} = (.+)$", text, re.MULTILINE)
        return m.group(1).strip() if m else None

    cm3 = value("filament used [cm3]")
    length = value("filament used [mm]")
    g = value("filament used [g]")
    t = value("estimated printing time (normal mode)")
    dia = value("filament_diameter")
    area = math.pi * (float(dia.split(",")[0]) if dia else _FILAMENT_MM) ** 2 / 4
    grams = float(g) if g else math.nan
    # The header rounds cm³ to 0.01 (a 1 mm part reads 0.00); its length has 0.01 mm.
    if length:
        exact = float(length) * area / 1000.0
        rho = value("filament_density")
        density = float(rho.split(",")[0]) if rho else math.nan
        cm3, grams = exact, exact * density if density > 0 else grams
    return {"filament_cm3": float(cm3) if cm3 is not None else math.nan,
            "filament_mm": float(length) if length else math.nan,
            "filament_g": grams if grams > 0 else math.nan,  # a profile without a density
            "minutes": _minutes(t) if t else math.nan,
            "support_cm3": _support_cm3(text, value("use_relative_e_distances") == "1", area)}


_MOVE_E = re.compile(r"^G[01]\b[^;]*?\bE(-?[\d.]+)")
_MOVE_XY = re.compile(r"^G[01]\b[^;]*?\b[XY]-?[\d.]")


def _support_cm3(text: str, relative: bool, area: float) -> float:
    """Filament laid under ``;TYPE:Support material…`` (mm of filament → cm³).

    Only moves that go somewhere while they extrude lay filament: a retraction and its
    unretraction (``G1 E.8`` with no X or Y) move the filament back and forth on the spot,
    and counted as laid they once made a support of many small islands larger than the
    whole print.
    """
    total, e, support = 0.0, 0.0, False
    for line in text.splitlines():
        if line.startswith(";TYPE:"):
            support = line.startswith(";TYPE:Support material")
            continue
        if line.startswith("G92") and " E" in line:
            e = float(line.split(" E", 1)[1].split()[0])
            continue
        if not line.startswith(("G1 ", "G0 ")):
            continue
        m = _MOVE_E.match(line)
        if not m:
            continue
        v = float(m.group(1))
        step = v if relative else v - e
        e = e + v if relative else v
        if support and step > 0 and _MOVE_XY.match(line):
            total += step
    return total * area / 1000.0


def _strict(d: dict) -> dict:
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in d.items()}


def _from_cache(d: dict) -> dict:
    return {k: (math.nan if v is None and k not in ("message", "profile") else v)
            for k, v in d.items()}


def slice_for_print(mesh: trimesh.Trimesh, report: dict | None = None, **kw) -> dict:
    """Slice ``mesh`` as its print checks would print it: their size and orientation.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    report : dict, optional
        Its :func:`gielis.aesthetics.printability.printability` report; without one the
        mesh is checked at its own size in mm.
    **kw
        As for :func:`slice_mesh`.

    Returns
    -------
    dict
        :func:`slice_mesh`'s result with ``orientation`` (the one printed).
    """
    # lazy: the print checks load the ray engine; slicing alone does not need them
    from gielis.aesthetics.printability import as_printed, printability

    if report is None:
        report = printability(mesh, size_mm=None)
    return {**slice_mesh(as_printed(mesh, report), **kw), "orientation": report["orientation"]}


def _task(kw, item):
    vertices, faces, report = item
    try:
        return slice_for_print(trimesh.Trimesh(vertices, faces, process=False), report, **kw)
    except SlicerMissing:
        raise
    except Exception as e:  # noqa: BLE001  (one shape failing must not stop the batch)
        return {"ok": False, "message": f"could not slice: {type(e).__name__}: {e}"[:300],
                "cached": False}


def slice_meshes(meshes: Iterable[tuple[trimesh.Trimesh, dict | None]], *, workers: int = 1,
                 **kw) -> Iterator[dict]:
    """Slice many meshes in the worker pool; results in input order.

    Parameters
    ----------
    meshes : iterable of (mesh, report or None)
        Each mesh with its printability report (see :func:`slice_for_print`).
    workers : int
        Processes slicing at once (the slicer itself also uses threads).
    **kw
        As for :func:`slice_mesh`.

    Raises
    ------
    SlicerMissing
        Before any work, when the slicer is not installed.
    """
    find_slicer(kw.get("executable"))
    items = [(np.asarray(m.vertices), np.asarray(m.faces), r) for m, r in meshes]
    with make_executor(workers) as ex:
        yield from ex.map(_task, items, context=kw,
                          on_crash=lambda item, how: {"ok": False, "cached": False,
                                                      "message": f"the slicing worker {how}"})


def _file_task(kw, path):
    # lazy: the print checks load the ray engine
    from gielis.aesthetics.printability import printability

    try:
        mesh = trimesh.load_mesh(path, force="mesh")
        return slice_for_print(mesh, printability(mesh, size_mm=None), **kw)
    except SlicerMissing:
        raise
    except Exception as e:  # noqa: BLE001  (one file failing must not stop the others)
        return {"ok": False, "message": f"could not slice {Path(path).name}: "
                f"{type(e).__name__}: {e}"[:300], "cached": False}


def slice_files(paths: Iterable[str | Path], *, workers: int = 1, **kw) -> list[dict]:
    """Slice mesh files in mm (as exported) as their print checks would print them.

    Parameters
    ----------
    paths : iterable of path
        STL (or other trimesh-readable) files whose coordinates are millimetres.
    workers : int
        Processes slicing at once.
    **kw
        As for :func:`slice_mesh`.

    Returns
    -------
    list of dict
        One :func:`slice_for_print` result per path, in order.
    """
    find_slicer(kw.get("executable"))
    with make_executor(workers) as ex:
        return list(ex.map(_file_task, [str(p) for p in paths], context=kw))


def card_fields(result: dict | None) -> dict:
    """Return the slicer's result as the flat ``slicer_*`` fields records and cards carry.

    ``slicer_ok`` (bool), ``slicer_message`` (str), ``slicer_minutes``,
    ``slicer_filament_g``, ``slicer_filament_cm3``, ``slicer_support_cm3``,
    ``slicer_volume_ratio`` (floats; None where not known, so JSON stays strict).

    Parameters
    ----------
    result : dict or None
        A :func:`slice_mesh` result.
    """
    if not result:
        return {}
    f = _strict(result)
    return {"slicer_ok": bool(result.get("ok")), "slicer_message": result.get("message", ""),
            "slicer_minutes": f.get("minutes"), "slicer_filament_g": f.get("filament_g"),
            "slicer_filament_cm3": f.get("filament_cm3"),
            "slicer_support_cm3": f.get("support_cm3") if result.get("supports") else None,
            "slicer_volume_ratio": f.get("extruded_ratio")}


def card_text(fields: dict) -> str:
    """``"≈ 45 min · 12 g"`` (``"≈ 2 h 5 min · 40 g"``) from :func:`card_fields`; ``""`` else.

    Parameters
    ----------
    fields : dict
        Holding ``slicer_ok``, ``slicer_minutes`` and ``slicer_filament_g``.

    Examples
    --------
    >>> card_text({"slicer_ok": True, "slicer_minutes": 44.6, "slicer_filament_g": 12.2})
    '≈ 45 min · 12 g'
    >>> card_text({"slicer_ok": True, "slicer_minutes": 125, "slicer_filament_g": 40})
    '≈ 2 h 5 min · 40 g'
    """
    m, g = fields.get("slicer_minutes"), fields.get("slicer_filament_g")
    if not fields.get("slicer_ok") or m is None or g is None:
        return ""
    m = round(float(m))
    t = f"{m} min" if m < 60 else f"{m // 60} h {m % 60} min"
    return f"≈ {t} · {float(g):.0f} g" if g >= 1 else f"≈ {t} · {float(g):.1f} g"
