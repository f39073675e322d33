import os

import pytest

from tloss.atomic import atomic_open, write_text


def test_atomic_write_replaces_and_uses_umask_mode(tmp_path):
    f = tmp_path / "x.txt"
    f.write_text("old")
    write_text(f, "new")
    assert f.read_text() == "new"
    u = os.umask(0o022)
    os.umask(u)
    assert f.stat().st_mode & 0o777 == 0o666 & ~u
    assert os.listdir(tmp_path) == ["x.txt"]


def test_failed_write_leaves_old_file_and_no_temp(tmp_path):
    f = tmp_path / "x.txt"
    f.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_open(f) as fh:
            fh.write("half")
            raise RuntimeError("crash mid-write")
    assert f.read_text() == "old" and os.listdir(tmp_path) == ["x.txt"]


def test_failed_first_write_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_open(tmp_path / "y.txt") as fh:
            fh.write("half")
            raise RuntimeError
    assert os.listdir(tmp_path) == []
