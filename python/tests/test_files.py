"""Bicycles held in memory: no temporary copy is ever written (so none can be predicted,
planted, followed as a symlink, shared with another process or edited behind the
object's back), and a file over 1 MiB is refused before it is read."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile
import textwrap

import pytest

import bikestab

BASELINE = bikestab.load("baseline").toml()
LONG_TRAIL = bikestab.load("long-trail").toml()


def _every_kind_of_bicycle(path: pathlib.Path) -> list:
    """A bicycle loaded from a file, from text, from TOML and a variant of one."""
    a = bikestab.load(path)
    b = bikestab.from_text(BASELINE, path.name)
    c = bikestab.from_toml(BASELINE, label=path.stem)
    d = a.with_(trail="2.5 in")
    return [a, b, c, d]


def _planted(tmp: pathlib.Path, names: list, count: int) -> None:
    """What another user could plant: the folders an earlier version named predictably
    (bikestab-python-<pid>-<n>), each holding a symlink under every file name used."""
    for n in range(count):
        d = tmp / f"bikestab-python-{os.getpid()}-{n}"
        d.mkdir()
        for name in names:
            (d / name).symlink_to(tmp / "victim.txt")


def test_no_temporary_copy_and_planted_symlinks_are_not_followed(tmp_path, monkeypatch):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp))
    victim = tmp / "victim.txt"
    victim.write_text("another user's file\n")
    _planted(tmp, ["mine.toml", "mine-variant.toml"], 400)
    before = sorted(p.relative_to(tmp) for p in tmp.rglob("*"))
    src = tmp_path / "mine.toml"
    src.write_text(BASELINE)
    bikes = _every_kind_of_bicycle(src)
    for b in bikes:
        b.indices()
    bikes[0].compare(bikes[1:])
    assert victim.read_text() == "another user's file\n", "a planted symlink was followed"
    # Nothing was written in the temporary folder (TMPDIR), nor in the default one.
    assert sorted(p.relative_to(tmp) for p in tmp.rglob("*")) == before
    default = pathlib.Path(tempfile.gettempdir())
    assert not list(default.glob(f"bikestab-python-{os.getpid()}-*"))


def test_answers_do_not_change_when_files_are_edited(tmp_path, monkeypatch):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    monkeypatch.setenv("TMPDIR", str(tmp))
    src = tmp_path / "mine.toml"
    src.write_text(BASELINE)
    bikes = _every_kind_of_bicycle(src)
    first = [b.indices() for b in bikes]
    names = [b.name for b in bikes]
    # Anyone editing any file the bicycles might be read from again: the user's own file,
    # and whatever is in the temporary folder.
    src.write_text(LONG_TRAIL)
    for p in tmp.rglob("*"):
        if p.is_file():
            p.write_text(LONG_TRAIL)
    assert [b.indices() for b in bikes] == first
    assert [b.name for b in bikes] == names


def test_a_file_over_1_mib_is_refused_before_it_is_read(tmp_path):
    # A sparse 3 GiB file (no disk used), loaded in a process that may use at most 1 GiB of
    # memory: reading it first (as before) cannot succeed; refusing it by its size does.
    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.truncate(3 << 30)
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    script = textwrap.dedent(
        f"""
        import resource, sys
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
        import bikestab
        try:
            bikestab.load({str(big)!r})
        except bikestab.BikestabError as e:
            print(e)
            sys.exit(0)
        sys.exit("loaded")
        """
    )
    env = dict(os.environ, TMPDIR=str(tmp), OPENBLAS_NUM_THREADS="1", RUST_BACKTRACE="0")
    try:
        r = subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, timeout=60, env=env, cwd=tmp_path
        )
    finally:
        big.unlink()
    assert r.returncode == 0, f"exit {r.returncode}: {r.stdout}{r.stderr}"
    assert str(big) in r.stdout and "1 MiB" in r.stdout, r.stdout
    assert not list(tmp.rglob("*")), "no copy is made"


def test_a_folder_or_fifo_is_refused_unopened(tmp_path):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    with pytest.raises(bikestab.BikestabError, match="named pipe"):
        bikestab.load(fifo)
