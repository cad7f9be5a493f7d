"""Vary the vehicle mass of a study over 5 values and plot the Pareto front of motor mass
against energy per shift of each run with matplotlib.

    pip install ./python matplotlib
    python examples/python/mass_sweep.py                  # the default study: a few minutes
    python examples/python/mass_sweep.py --quick          # the small test study: seconds
    python examples/python/mass_sweep.py --out front.png --masses 3500,4500,5500,6500,7500

The front is that of the study's objectives (`[objectives] minimize`); the study must
minimize `motor_mass` and `energy_per_shift` (the default), whose columns of `pareto.csv`
are `motor_mass_kg` and `energy_per_shift_kwh`. Runs without a display (the Agg backend
writes the PNG). Prints, last, a JSON line with the number of Pareto-optimal sets of each
mass.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import motorsizer  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
X, Y = "motor_mass_kg", "energy_per_shift_kwh"  # the objectives' columns of pareto.csv


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--study", default=str(REPO / "studies/sweeper.toml"))
    ap.add_argument(
        "--quick",
        action="store_true",
        help="the small test study tests/data/studies/small.toml in place of --study",
    )
    ap.add_argument("--masses", default="3500,4000,4500,5000,5500", help="vehicle masses, kg")
    ap.add_argument("--out", default="mass_sweep.png", help="the PNG to write")
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()

    study = motorsizer.Study.load(REPO / "tests/data/studies/small.toml" if args.quick else args.study)
    masses = [float(m) for m in args.masses.split(",")]

    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)
    fronts = {}
    for mass in masses:
        result = motorsizer.run(study.with_changes({"vehicle.mass_kg": mass}), jobs=args.jobs)
        front = result.pareto
        if not {X, Y} <= set(front.columns):
            raise SystemExit(
                f"{study.origin}: pareto.csv has no {X} and {Y} columns; the study's "
                "[objectives] minimize must list motor_mass and energy_per_shift"
            )
        front = front.sort_values(X)
        fronts[f"{mass:g}"] = len(front)
        if front.empty:  # no drive set meets the requirements at this mass
            ax.plot([], [], " ", label=f"{mass:g} kg: no feasible set")
            continue
        ax.step(
            front[X],
            front[Y],
            where="post",
            marker="o",
            label=f"{mass:g} kg",
        )
    ax.set_xlabel("motor mass of the drive set, kg")
    ax.set_ylabel("energy per shift of the drive set, kWh")
    ax.set_title(f"{study.name}: Pareto fronts by vehicle mass")
    ax.grid(True, alpha=0.3)
    ax.legend(title="vehicle mass")
    fig.tight_layout()
    fig.savefig(args.out)
    print(json.dumps(fronts))


if __name__ == "__main__":
    main()
