"""The Python API: studies and catalogs round trip, changes re-validate, errors are exceptions
carrying the command line's messages, panics and Ctrl-C are handled at the boundary."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pandas as pd
import pytest

import motorsizer as ms
from conftest import REPO, SMALL, run_cli


def test_version_is_the_crates():
    cargo = (REPO / "Cargo.toml").read_text()
    assert f'version = "{ms.__version__}"' in cargo


def test_study_load_and_properties():
    s = ms.Study.load(SMALL)
    assert s.name == "small"
    assert s.path == Path(SMALL)
    assert s.base_dir == Path(SMALL).parent
    assert [n for n, _ in s.drives] == ["traction", "fan", "hydraulic"]
    assert [k for _, k in s.drives] == ["traction", "fan", "pump"]
    assert s.catalog_path.name == "motors.csv"
    assert s.design_count() == 26


def test_study_dict_round_trip():
    s = ms.Study.load(SMALL)
    d = s.to_dict()
    assert d["vehicle"]["mass_kg"] == 4500.0
    assert isinstance(d["drive"], list) and d["drive"][0]["name"] == "traction"
    again = ms.Study.from_dict(d, base_dir=s.base_dir)
    assert again.to_dict() == d
    assert again.design_count() == s.design_count()
    assert again.catalog_path == s.catalog_path
    # And through the TOML text.
    assert ms.Study.from_toml(again.to_toml(), base_dir=s.base_dir).to_dict() == d


def test_with_changes_by_key_name_and_index():
    s = ms.Study.load(SMALL)
    c = s.with_changes(
        {
            "vehicle.mass_kg": 4000,
            "drive.traction.motors": ["emrax-268-mv-cc"],
            "drive.1.sweep.set_points_rpm": None,
        }
    )
    d = c.to_dict()
    assert d["vehicle"]["mass_kg"] == 4000
    assert d["drive"][0]["motors"] == ["emrax-268-mv-cc"]
    assert "set_points_rpm" not in d["drive"][1].get("sweep", {})
    assert c.design_count() < s.design_count()
    # The original is unchanged.
    assert s.to_dict()["vehicle"]["mass_kg"] == 4500.0
    assert c.catalog_path == s.catalog_path


def test_with_changes_bad_keys_raise_input_error():
    s = ms.Study.load(SMALL)
    with pytest.raises(ms.InputError, match="no element named 'nope'.*traction, fan, hydraulic"):
        s.with_changes({"drive.nope.motors": "all"})
    with pytest.raises(ms.InputError, match="index 9"):
        s.with_changes({"drive.9.motors": "all"})




def test_bad_values_raise_every_error_at_once():
    s = ms.Study.load(SMALL)
    with pytest.raises(ms.InputError) as e:
        s.with_changes({"vehicle.mass_kg": -1.0, "drive.traction.gearbox.efficiency": 1.5})
    errors = e.value.errors
    assert len(errors) == 2, errors
    assert any("vehicle.mass_kg" in x and "-1" in x for x in errors), errors
    assert any("gearbox.efficiency" in x and "1.5" in x for x in errors), errors
    assert all(str(x) in str(e.value) for x in errors)
    assert isinstance(e.value, ms.MotorsizerError)


def test_structural_errors_list_every_key():
    s = ms.Study.load(SMALL)
    with pytest.raises(ms.InputError) as e:
        s.with_changes({"vehicle.mass_kgg": 1.0, "battery.nonsense": 2})
    assert len(e.value.errors) >= 2
    assert any("mass_kgg" in x for x in e.value.errors)
    assert any("nonsense" in x for x in e.value.errors)


def test_errors_are_the_command_lines(tmp_path, cli):
    """A bad study file: the same messages as `motorsizer run`, every one of them."""
    text = (REPO / SMALL).read_text()
    text = text.replace("mass_kg = 4500.0", "mass_kg = -4500.0").replace(
        "c_d = 0.65", "c_d = -0.65"
    )
    text = text.replace('catalog = "../../../catalogs/motors.csv"', f'catalog = "{REPO}/catalogs/motors.csv"')
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ms.InputError) as e:
        ms.Study.load(bad)
    p = run_cli(cli, "run", str(bad), "--out", str(tmp_path / "out"), check=False)
    assert p.returncode == 2
    assert len(e.value.errors) == 2
    for x in e.value.errors:
        assert x.strip() in p.stderr, (x, p.stderr)
        assert str(bad) in x and ":" in x


def test_missing_file_and_not_a_dict():
    with pytest.raises(ms.InputError, match="cannot read"):
        ms.Study.load("no/such/study.toml")
    with pytest.raises(ms.InputError):
        ms.Study.from_dict({"name": "x", "catalog": "c.csv", "vehicle": {"mass_kg": math.nan}})
    with pytest.raises(ms.InputError):
        ms.Study.from_dict({"name": object()})


def test_catalog_round_trip_and_dtypes():
    c = ms.Catalog.load("catalogs/motors.csv")
    assert len(c) == len(c.ids) > 50
    df = c.to_pandas()
    assert list(df["id"]) == c.ids
    assert pd.api.types.is_string_dtype(df["id"])
    assert pd.api.types.is_string_dtype(df["notes"])
    assert df["mass_kg"].dtype == "float64"
    assert df["cont_torque_nm"].dtype == "float64"
    again = ms.Catalog.from_pandas(df, base_dir="catalogs")
    assert again.ids == c.ids
    assert again.to_pandas().equals(df)


def test_catalog_from_pandas_runs_as_the_file(tmp_path):
    s = ms.Study.load(SMALL)
    c = ms.Catalog.load(s.catalog_path)
    via_df = ms.Catalog.from_pandas(c.to_pandas(), base_dir=s.catalog_path.parent, name="motors.csv")
    a = ms.run(s, catalog=c, progress=False)
    b = ms.run(s, catalog=via_df, progress=False)
    assert a.files["designs.csv"] == b.files["designs.csv"]
    assert a.files["pareto.csv"] == b.files["pareto.csv"]


def test_bad_catalog_rows_raise_every_problem():
    df = ms.Catalog.load("catalogs/motors.csv").to_pandas()
    df.loc[0, "mass_kg"] = -1.0
    df.loc[3, "cont_torque_nm"] = -5.0
    with pytest.raises(ms.InputError) as e:
        ms.Catalog.from_pandas(df, base_dir="catalogs", name="edited.csv")
    errors = e.value.errors
    assert len(errors) == 2, errors
    assert errors[0].startswith("catalogs/edited.csv:2:") and "mass_kg" in errors[0]
    assert errors[1].startswith("catalogs/edited.csv:5:") and "cont_torque_nm" in errors[1]


def test_bad_jobs_and_unknown_drive():
    s = ms.Study.load(SMALL)
    with pytest.raises(ms.InputError, match="jobs=0"):
        ms.run(s, jobs=0)
    with pytest.raises(ms.InputError, match='drive="nope"'):
        ms.simulate(s, drive="nope")
    with pytest.raises(ms.InputError, match="not in the catalog"):
        ms.simulate(s, drive="hydraulic", motor="no-such-motor")


def test_a_rust_panic_is_an_internal_error():
    with pytest.raises(ms.InternalError, match="a test panic"):
        ms._native._panic_for_test()
    assert issubclass(ms.InternalError, ms.MotorsizerError)
    assert issubclass(ms.InputError, ms.MotorsizerError)


def test_progress_and_the_gil_is_released():
    s = ms.Study.load(SMALL)
    seen = []
    ticks = 0
    stop = threading.Event()

    def spin():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=spin)
    t.start()
    try:
        r = ms.run(s, jobs=1, progress=lambda done, total: seen.append((done, total)))
    finally:
        stop.set()
        t.join()
    assert seen and seen[-1] == (26, 26)
    assert all(total == 26 for _, total in seen)
    assert ticks > 10  # Python ran while the sweep did
    assert len(r.designs) == 26


def test_an_error_in_the_progress_callback_stops_the_run():
    s = ms.Study.load(SMALL)

    def boom(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        ms.run(s, progress=boom)


def test_ctrl_c_stops_the_sweep_and_leaves_nothing(tmp_path):
    """SIGINT during the default study's sweep: KeyboardInterrupt within seconds, and no
    folder or file left in the temporary folder. The signal is sent when the first progress
    call says the sweep runs (the whole run takes under 2 s on 2 cores: a fixed delay would
    race it). The child restores Python's own SIGINT handler: a child of a shell's background
    job inherits SIGINT ignored, and Python then installs none."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    code = textwrap.dedent(
        """
        import signal, sys, time, motorsizer as ms
        signal.signal(signal.SIGINT, signal.default_int_handler)
        s = ms.Study.load("studies/sweeper.toml")
        t = None
        def sweeping(done, total):
            global t
            if t is None:
                t = time.monotonic()
                print("sweeping", flush=True)
        try:
            ms.run(s, progress=sweeping)
            print("finished", flush=True)
        except KeyboardInterrupt:
            print(f"interrupted after {time.monotonic() - t:.2f} s", flush=True)
        """
    )
    env = dict(os.environ, TMPDIR=str(tmp))
    p = subprocess.Popen(
        [sys.executable, "-c", code], cwd=REPO, env=env, stdout=subprocess.PIPE, text=True
    )
    assert p.stdout.readline().strip() == "sweeping"
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    stopped_in = time.monotonic() - sent
    assert out.startswith("interrupted"), out
    assert p.returncode == 0
    assert stopped_in < 10, stopped_in
    assert list(tmp.iterdir()) == []
