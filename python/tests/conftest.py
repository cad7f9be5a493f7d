"""Shared fixtures: the repository root as the working folder (the studies' relative paths are
the command line's), and the `motorsizer` command line to compare with."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SMALL = "tests/data/studies/small.toml"


@pytest.fixture(autouse=True)
def at_repo_root(monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(REPO)
    return REPO


@pytest.fixture(scope="session")
def cli() -> str:
    """The command line built from the same sources: $MOTORSIZER_CLI, else
    target/release/motorsizer (scripts/test.sh builds it before running pytest)."""
    exe = os.environ.get("MOTORSIZER_CLI") or str(REPO / "target/release/motorsizer")
    if not Path(exe).is_file():
        pytest.fail(
            f"{exe} is missing: build it with `cargo build --release --workspace --bins` "
            "(scripts/test.sh does) or set MOTORSIZER_CLI"
        )
    return exe


def run_cli(exe: str, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    p = subprocess.run([exe, *args], cwd=REPO, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"motorsizer {' '.join(args)} failed ({p.returncode}):\n{p.stderr}")
    return p


def tree(root: Path) -> dict[str, bytes]:
    """Every file under `root` by its `/`-separated relative path."""
    return {
        p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }
