"""`python -m varp warm` compiles the numba loops before the notebooks run (varp/warm.py)."""

import subprocess
import sys

import pytest

from varp.warm import PARTS, warm


def test_warm_names_an_unknown_part():
    with pytest.raises(ValueError, match=r"parts must be among \['kelly', 'sphere'\], got \['kely'\]"):
        warm(["kely"])


def test_a_warmed_cache_is_what_a_later_process_loads(tmp_path):
    """After `warm` into an empty cache, a new process finds the part's loop there: numba reports
    no compilation for the Kelly trajectory a notebook then runs (and one for the batch, which only
    the maps use and which is not warmed)."""
    env = {"NUMBA_CACHE_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}
    subprocess.run([sys.executable, "-m", "varp", "warm", "kelly"], check=True, env=env, timeout=300)
    assert any(tmp_path.rglob("*.nbi")), "warm wrote no cache index"
    script = (
        "from dataclasses import replace\n"
        "import numpy as np\n"
        "from varp.kelly import compiled as kc\n"
        "from varp.kelly.setups import kelly_setup\n"
        "s = replace(kelly_setup('fig03'), t_final=0.2)\n"
        "kc.trajectory(s)\n"
        "kc.batch(s, {'start_x': np.array([1.0, 2.0, 3.0])}, arrival_radius=0.5, collision_radius=0.25,"
        " workers=1, progress=False)\n"
        "print(sum(kc._kelly_record.stats.cache_misses.values()), sum(kc._kelly_batch.stats.cache_misses.values()))\n")
    out = subprocess.run([sys.executable, "-c", script], check=True, env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.stdout.split()[-2:] == ["0", "1"]


def test_every_part_has_a_warmer():
    assert all(callable(f) for f in PARTS.values())
