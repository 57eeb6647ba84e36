import os
import stat

import pytest

from gielis.shapes.atomic import atomic_path, atomic_write


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_new_files_get_the_umask_mode(tmp_path, umask):
    old = os.umask(umask)
    try:
        p = atomic_write(tmp_path / "a.json", "{}")
        with atomic_path(tmp_path / "b.stl") as tmp:
            tmp.write_bytes(b"x" * 84)
    finally:
        os.umask(old)
    for f in (p, tmp_path / "b.stl"):
        assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~umask


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    p = tmp_path / "keep.csv"
    atomic_write(p, "old")

    def boom(f):
        f.write(b"half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(p, boom)
    assert p.read_text() == "old"
    assert [x.name for x in tmp_path.iterdir()] == ["keep.csv"]
