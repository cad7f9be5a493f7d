"""`run` and `simulate` against the command line: the same files, byte for byte; the
DataFrames' columns and dtypes."""

from __future__ import annotations

import json

import pandas as pd
import pytest

import motorsizer as ms
from conftest import SMALL, run_cli, tree


@pytest.fixture(scope="module")
def small_run() -> ms.Result:
    return ms.run(ms.Study.load(SMALL), jobs=2, progress=False)


@pytest.fixture(scope="module")
def small_cli(cli, tmp_path_factory) -> dict[str, bytes]:
    out = tmp_path_factory.mktemp("cli") / "small"
    run_cli(cli, "run", SMALL, "--out", str(out), "--jobs", "1")
    return tree(out)


def test_run_files_equal_the_command_lines(small_run, small_cli):
    assert sorted(small_run.files) == sorted(small_cli)
    for name, data in small_cli.items():
        if name == "timing.json":  # wall times
            continue
        assert small_run.files[name] == data, name


def test_write_gives_the_command_lines_bytes(small_run, small_cli, tmp_path):
    out = tmp_path / "written"
    small_run.write(out)
    written = tree(out)
    assert sorted(written) == sorted(small_cli)
    assert {k: v for k, v in written.items() if k != "timing.json"} == {
        k: v for k, v in small_cli.items() if k != "timing.json"
    }
    with pytest.raises(FileExistsError):
        small_run.write(out)
    small_run.write(out, overwrite=True)


def test_summary_is_summary_json(small_run, small_cli):
    assert small_run.summary == json.loads(small_cli["summary.json"])
    assert small_run.summary["study"] == "small"
    assert set(small_run.timing) >= {"wall_time_s", "designs", "threads", "phases_s"}


def test_frames_columns_and_dtypes(small_run, small_cli):
    d = small_run.designs
    header = small_cli["designs.csv"].decode().splitlines()[0].split(",")
    assert list(d.columns) == header
    assert len(d) == 26
    assert d["design_id"].dtype == "int64"
    assert list(d["design_id"]) == list(range(26))
    assert d["feasible"].dtype == bool
    for col in ["drive", "kind", "motor_id", "binding_check", "message", "assumed"]:
        assert pd.api.types.is_string_dtype(d[col]), col
    for col in ["motor_mass_kg", "gear_ratio", "energy_dc_kwh", "rms_torque_nm"]:
        assert d[col].dtype == "float64", col
    assert set(d["drive"]) == {"traction", "fan", "hydraulic"}

    c = small_run.checks
    assert list(c.columns) == [
        "design_id", "drive", "check", "unit", "required", "available", "margin", "pass"
    ]
    assert c["pass"].dtype == bool and c["margin"].dtype == "float64"

    # pareto.csv and best.csv: rank (objective), the study's objectives' columns, the other
    # totals, the drives' groups; the names from the command line's files.
    objectives = [o["objective"] for o in small_cli_summary(small_cli)["best_sets"]["by_objective"]]
    columns = [
        o["column"]
        for o in small_cli_summary(small_cli)["best_sets"]["by_objective"][0]["set"]["objectives"]
    ]
    assert objectives == ["motor_mass", "energy_per_shift"]  # the default [objectives]
    assert columns == ["motor_mass_kg", "energy_per_shift_kwh"]

    p = small_run.pareto
    header = small_cli["pareto.csv"].decode().splitlines()[0].split(",")
    assert list(p.columns) == header
    assert list(p.columns[: 1 + len(columns)]) == ["rank", *columns]
    assert len(p) >= 2
    assert p["rank"].dtype == "int64" and list(p["rank"]) == list(range(1, len(p) + 1))
    for col in p.columns:
        if col == "rank" or col.endswith("_design_id"):
            assert p[col].dtype == "int64", col
        elif col.endswith("_motor_id") or col.endswith("_inverter_id"):
            assert pd.api.types.is_string_dtype(p[col]), col
        else:
            assert p[col].dtype == "float64", col
    assert p[columns[0]].is_monotonic_increasing  # ranked by the first objective
    assert p[columns[1]].is_monotonic_decreasing  # and so down the second, on a front

    b = small_run.best
    header = small_cli["best.csv"].decode().splitlines()[0].split(",")
    assert list(b.columns) == header
    assert list(b.columns) == ["objective", *p.columns[1:]]
    assert list(b["objective"]) == objectives
    assert pd.api.types.is_string_dtype(b["objective"])
    assert b[columns[0]].idxmin() == 0 and b[columns[1]].idxmin() == 1
    assert b[columns[0]].iloc[0] == p[columns[0]].min()
    assert b[columns[1]].iloc[1] == p[columns[1]].min()


def small_cli_summary(small_cli) -> dict:
    return json.loads(small_cli["summary.json"])


def test_figures_are_svg(small_run):
    figs = small_run.figures()
    assert {"pareto", "fig1", "fig3"} <= set(figs)
    for name, svg in figs.items():
        assert "<svg" in svg[:300] and svg.rstrip().endswith("</svg>"), name
    assert "<html" in small_run.report_html[:200].lower()


def test_the_default_study(cli):
    """The default study once (about 30 s on 2 cores): the best sets, as the issue's
    one-liner prints them: one per objective, in the study's order."""
    r = ms.run(ms.Study.load("studies/sweeper.toml"), progress=False)
    best = r.best
    assert list(best["objective"]) == ["motor_mass", "energy_per_shift"]
    assert [o["objective"] for o in r.summary["best_sets"]["by_objective"]] == list(best["objective"])
    assert r.summary["sweep"]["designs"] == len(r.designs) or len(r.designs) > 10_000
    assert best[["motor_mass_kg", "energy_per_shift_kwh", "set_mass_kg"]].notna().all().all()
    assert best["motor_mass_kg"].iloc[0] <= best["motor_mass_kg"].iloc[1]
    assert best["energy_per_shift_kwh"].iloc[1] <= best["energy_per_shift_kwh"].iloc[0]
    printed = str(best)
    assert "motor_mass" in printed and "energy_per_shift" in printed


@pytest.mark.parametrize(
    "drive, extra_py, extra_cli",
    [
        ("traction", {}, []),
        ("traction", {"motor": "emrax-228-mv-lc", "ratio": 9.0, "seed": 3}, ["--motor", "emrax-228-mv-lc", "--ratio", "9", "--seed", "3"]),
        ("fan", {}, []),
        ("hydraulic", {"motor": "emrax-208-hv-lc"}, ["--motor", "emrax-208-hv-lc"]),
    ],
)
def test_simulate_equals_the_command_line(cli, tmp_path, drive, extra_py, extra_cli):
    s = ms.Study.load(SMALL)
    sim = ms.simulate(s, drive=drive, **extra_py)
    out = tmp_path / "cli"
    run_cli(cli, "simulate", SMALL, "--drive", drive, *extra_cli, "--out", str(out))
    assert sim.files == tree(out)
    trace, summary = sim
    header = tree(out)["trace.csv"].decode().splitlines()[0].split(",")
    assert list(trace.columns) == header
    assert all(trace[c].dtype == "float64" for c in trace.columns)
    assert len(trace) > 10
    assert summary == json.loads(tree(out)["summary.json"])
