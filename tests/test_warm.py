"""`python -m varp.warm` compiles the numba loops before the notebooks run (varp/warm.py)."""

import subprocess
import sys
import tempfile

import pytest

from varp.warm import PARTS, warm


def test_warm_names_an_unknown_part():
    with pytest.raises(ValueError, match=r"parts must be among \['kelly', 'sphere'\], got \['kely'\]"):
        warm(["kely"])


# what a notebook runs after each part, and the loops it must then find in the cache
LATER = {
    "kelly": ("from varp.kelly import compiled as c\nfrom varp.kelly.setups import kelly_setup\n"
              "c.trajectory(replace(kelly_setup('fig03'), t_final=0.2))\n", ["c._kelly_record"]),
    "sphere": ("from varp.mvarp import compiled as c\nfrom varp.mvarp.setups import sphere_setup\n"
               "s = replace(sphere_setup('fig15a'), steps=20)\nc.trajectory(s)\n"
               "c.batch(s, {'alpha': np.array([1.0, 3.0, 5.0])}, arrival_radius=0.1, capture_radius=0.2,"
               " steps=20, workers=1, progress=False)\n", ["c._sphere_record", "c._sphere_batch"]),
}


@pytest.mark.slow     # make figures' machinery, like tests/test_build.py: `make check`
@pytest.mark.parametrize("part", sorted(PARTS))
def test_a_warmed_cache_is_what_a_later_process_loads(tmp_path, part):
    """After `warm PART` into an empty cache, a new process that runs what the notebooks run finds
    the part's loops there: numba reports no cache miss for them."""
    env = {"NUMBA_CACHE_DIR": str(tmp_path), "PATH": "/usr/bin:/bin"}
    subprocess.run([sys.executable, "-m", "varp.warm", part], check=True, env=env, timeout=300)
    assert any(tmp_path.rglob("*.nbi")), "warm wrote no cache index"
    code, loops = LATER[part]
    script = ("from dataclasses import replace\nimport numpy as np\n" + code
              + f"print(sum(sum(f.stats.cache_misses.values()) for f in [{', '.join(loops)}]))\n")
    out = subprocess.run([sys.executable, "-c", script], check=True, env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.stdout.split()[-1] == "0"


@pytest.mark.slow
def test_an_unwarmed_cache_misses():
    """The check above can fail: in an empty cache, the Kelly run is compiled (one miss)."""
    with tempfile.TemporaryDirectory() as empty:
        env = {"NUMBA_CACHE_DIR": empty, "PATH": "/usr/bin:/bin"}
        code, loops = LATER["kelly"]
        script = ("from dataclasses import replace\n" + code
                  + f"print(sum(sum(f.stats.cache_misses.values()) for f in [{', '.join(loops)}]))\n")
        out = subprocess.run([sys.executable, "-c", script], check=True, env=env, capture_output=True,
                             text=True, timeout=300)
    assert out.stdout.split()[-1] == "1"
