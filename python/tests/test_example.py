"""examples/python/mass_sweep.py runs without a display (Agg) and draws a non-blank picture."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import matplotlib.image
import numpy as np

from conftest import REPO


def test_mass_sweep_example(tmp_path):
    png = tmp_path / "front.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("DISPLAY", None)
    p = subprocess.run(
        [sys.executable, "examples/python/mass_sweep.py", "--quick", "--masses", "3000,3500,4000,4250,4500", "--out", str(png)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stderr
    fronts = json.loads(p.stdout.strip().splitlines()[-1])
    assert len(fronts) == 5 and all(n > 0 for n in fronts.values()), fronts
    img = matplotlib.image.imread(png)
    assert img.shape[0] > 200 and img.shape[1] > 200
    rgb = img[..., :3]
    not_white = (rgb < 0.95).any(axis=-1).mean()
    assert not_white > 0.02, not_white  # axes, labels and five fronts
    colours = {tuple(np.round(px, 1)) for px in rgb.reshape(-1, 3)[::7]}
    assert len(colours) > 5  # more than black on white


def test_the_readmes_example(tmp_path, monkeypatch):
    """The README's Python example, on the small test study and into a temporary folder."""
    import re

    import matplotlib

    matplotlib.use("Agg")
    text = (REPO / "README.md").read_text()
    section = text[text.index("## Python") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 12
    code = code.replace('"studies/sweeper.toml"', '"tests/data/studies/small.toml"')
    code = code.replace("[4000, 4500, 5000]", "[4000, 4500]")
    code = code.replace('"results/sweeper-5000"', repr(str(tmp_path / "out")))
    exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "out" / "designs.csv").is_file()
