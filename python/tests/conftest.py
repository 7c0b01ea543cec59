"""Shared fixtures: where the repository, the CLI binary and the example data are."""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def shared_dir() -> pathlib.Path | None:
    """The project's shared/ folder: $BIKESTAB_SHARED, or shared/ beside the repository
    (as CI lays it), or beside the worktree's parent."""
    candidates = []
    if os.environ.get("BIKESTAB_SHARED"):
        candidates.append(pathlib.Path(os.environ["BIKESTAB_SHARED"]))
    candidates += [REPO.parent / "shared", REPO / "shared", pathlib.Path("/work/shared")]
    for c in candidates:
        if (c / "data" / "bicycleparameters").is_dir():
            return c
    return None


def cli_binary() -> pathlib.Path | None:
    """The built `bikestab` binary: $BIKESTAB_BIN, else the newest of target/{release,debug}."""
    if os.environ.get("BIKESTAB_BIN"):
        p = pathlib.Path(os.environ["BIKESTAB_BIN"])
        return p if p.is_file() else None
    found = [REPO / "target" / d / "bikestab" for d in ("release", "debug")]
    found = [p for p in found if p.is_file()]
    return max(found, key=lambda p: p.stat().st_mtime) if found else None


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI and returns its stdout; skips when the binary is not built."""
    exe = cli_binary()
    if exe is None:
        pytest.skip("the bikestab binary is not built (cargo build -p bikestab-cli); set BIKESTAB_BIN")

    def run(*args: str, ok_codes=(0,)) -> str:
        env = dict(os.environ, RUST_BACKTRACE="0")
        r = subprocess.run(
            [str(exe), *args], capture_output=True, text=True, timeout=120, env=env
        )
        assert r.returncode in ok_codes, f"bikestab {' '.join(args)} failed: {r.stderr}"
        return r.stdout

    return run


@pytest.fixture(scope="session")
def shared():
    d = shared_dir()
    if d is None:
        pytest.skip("shared/data/bicycleparameters not found; set BIKESTAB_SHARED")
    return d
