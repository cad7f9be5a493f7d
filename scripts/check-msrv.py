#!/usr/bin/env python3
"""Checks the workspace's declared minimum Rust version (`rust-version` of Cargo.toml) against
the dependency tree: it must be at least the edition's minimum (2024: 1.85) and at least every
resolved dependency's own `rust-version` (normal, build and dev dependencies of every
workspace member, from `cargo metadata` and Cargo.lock). Prints the binding dependencies and
exits 1 when the declared version is too low.

Run from anywhere: scripts/check-msrv.py
Compiling with the declared toolchain itself is a separate check (`cargo +1.xx test`) that
needs that toolchain installed.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EDITION_MINIMUM = {"2015": (1, 0, 0), "2018": (1, 31, 0), "2021": (1, 56, 0), "2024": (1, 85, 0)}


def version(v: str) -> tuple[int, int, int]:
    """`1.89` and `1.89.0` alike, as (major, minor, patch)."""
    parts = [int(x) for x in v.split(".")] + [0, 0]
    return (parts[0], parts[1], parts[2])


def main() -> int:
    root = Path(__file__).resolve().parents[1]
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--locked"],
            cwd=root,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )
    members = set(meta["workspace_members"])
    packages = {p["id"]: p for p in meta["packages"]}
    resolved = {n["id"] for n in meta["resolve"]["nodes"]}
    problems = []
    declared = None
    for pid in sorted(members):
        p = packages[pid]
        rv = p.get("rust_version")
        if rv is None:
            problems.append(f"{p['name']}: no rust-version in its Cargo.toml")
            continue
        declared = version(rv) if declared is None else min(declared, version(rv))
        need = EDITION_MINIMUM.get(p["edition"], (0, 0, 0))
        if version(rv) < need:
            problems.append(
                f"{p['name']}: rust-version {rv} is below edition {p['edition']}'s minimum "
                f"{'.'.join(map(str, need))}"
            )
    deps = [
        (version(p["rust_version"]), p["name"], p["version"], p["rust_version"])
        for pid, p in packages.items()
        if pid in resolved and pid not in members and p.get("rust_version")
    ]
    deps.sort(reverse=True)
    highest = deps[0][0] if deps else (0, 0, 0)
    for v, name, ver, rv in deps:
        if declared is not None and v > declared:
            problems.append(f"dependency {name} {ver} needs Rust {rv}")
    top = ", ".join(f"{n} {ver} ({rv})" for v, n, ver, rv in deps if v == highest)
    print(
        f"check-msrv: declared rust-version {'.'.join(map(str, declared or ()))}; the highest "
        f"of {len(deps)} dependencies: {'.'.join(map(str, highest))} ({top})"
    )
    for p in problems:
        print(f"check-msrv: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
