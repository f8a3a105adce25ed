"""Nothing half-written: figures are written atomically, and an interrupted or failed `make figures`
leaves the committed figure as it was; the next run completes and gives the same bytes."""

import hashlib
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.figure
import nbformat
import pytest

from varp.numba_cache import cache_dir
from varp.saving import save_figure

ROOT = Path(__file__).resolve().parent.parent


def test_save_figure_leaves_nothing_when_writing_fails(tmp_path, monkeypatch):
    fig = matplotlib.figure.Figure(figsize=(2, 2), layout="constrained")   # nothing cut at its edge
    fig.add_subplot().plot([0, 1], [0, 1])

    def broken_savefig(fname, **kwargs):
        Path(fname).write_bytes(b"\x89PNG half")  # part of a file, then the failure
        raise KeyboardInterrupt

    monkeypatch.setattr(fig, "savefig", broken_savefig)
    with pytest.raises(KeyboardInterrupt):
        save_figure(fig, tmp_path / "f.png")
    assert list(tmp_path.iterdir()) == []


def test_save_figure_gives_the_same_bytes_twice(tmp_path):
    fig = matplotlib.figure.Figure(figsize=(3, 2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot([0, 1, 2], [2, 0, 1])
    ax.set_title("same inputs, same bytes")
    a = save_figure(fig, tmp_path / "a.png").read_bytes()
    b = save_figure(fig, tmp_path / "b.png").read_bytes()
    assert a == b and b"Software" not in a


def test_save_figure_gives_the_same_pdf_twice(tmp_path):
    fig = matplotlib.figure.Figure(figsize=(3, 2))
    fig.add_subplot().plot([0, 1, 2], [2, 0, 1])
    a = save_figure(fig, tmp_path / "a.pdf").read_bytes()
    b = save_figure(fig, tmp_path / "b.pdf").read_bytes()
    assert a.startswith(b"%PDF") and a == b and b"CreationDate" not in a


def test_every_paper_figure_has_its_vector_copy():
    """Figures 2-20 (and their variants) come as a PNG and a PDF, made by the same run."""
    pngs = sorted(p.stem for p in (ROOT / "figures").glob("fig*.png"))
    pdfs = sorted(p.stem for p in (ROOT / "figures").glob("fig*.pdf"))
    assert len(pngs) >= 19 and pngs == pdfs
    for stem in pdfs:
        head = (ROOT / "figures" / f"{stem}.pdf").read_bytes()[:8]
        assert head.startswith(b"%PDF"), stem


@pytest.fixture
def project_copy(tmp_path):
    """A copy of the project (sharing its .venv) where `make figures` may be broken at will.

    Files keep their times (copy2), numba's cache for this tree's loops (build/numba/<key>,
    `varp.numba_cache`) comes along, so the copy loads the compiled loops instead of compiling them
    again, and the venv's stamp stays valid. The
    figures are then dated after everything, so that a test's own change makes stale exactly the
    figures it means to (a batch reruns only its stale figures)."""
    dst = tmp_path / "project"
    dst.mkdir()
    for name in ("Makefile", "environment.txt"):
        shutil.copy2(ROOT / name, dst / name)
    for name in ("varp", "data", "notebooks", "figures"):
        shutil.copytree(ROOT / name, dst / name, copy_function=shutil.copy2)
    (dst / ".venv").symlink_to(ROOT / ".venv")
    cache = cache_dir(ROOT)
    if cache.is_dir():
        shutil.copytree(cache, cache_dir(dst), copy_function=shutil.copy2)
    env = dict(os.environ, PYTHONPATH=str(dst))  # the copy's varp, not the original's
    subprocess.run(["make", "--no-print-directory", "build/params/kelly/.split", "build/params/sphere/.split"],
                   cwd=dst, env=env, check=True, capture_output=True)
    now = time.time()   # after every copied file's time and the split's
    for made in [*(dst / "figures").iterdir(), *(dst / "data" / n for n in ("claim_support.csv", "claim_robustness.csv",
                                                                       "robot_support.csv"))]:
        os.utime(made, (now, now))   # what make figures makes, support's tables included
    return dst, env


def _snapshot(dst) -> dict:
    """Every file of figures/ and data/, by name, with its bytes' hash."""
    return {str(p.relative_to(dst)): hashlib.sha256(p.read_bytes()).hexdigest()
            for folder in ("figures", "data") for p in sorted((dst / folder).iterdir())}


def _default_signals():
    # A test run started in the background by a shell without job control inherits SIGINT ignored,
    # and so would make: give it the default disposition, as a terminal's Ctrl-C meets it.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _make(dst, env, target, **kwargs):
    return subprocess.Popen(["make", "--no-print-directory", target], cwd=dst, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=_default_signals, **kwargs)


FIG02 = "fig02,Fig 2,\"single target, no obstacles\",0.2,4.5,0.064,300,0.01,"


def _slow_fig02(dst) -> str:
    """Make fig02's run last long enough to be interrupted under way (t_final 300 s -> 30000 s);
    returns the table's original text."""
    table = dst / "data" / "kelly_experiments.csv"
    text = table.read_text()
    assert FIG02 in text
    table.write_text(text.replace(FIG02, FIG02.replace(",300,", ",30000,")))
    return text


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "kill-9"])
def test_interrupted_figure_run_leaves_the_figure_whole(project_copy, sig):
    dst, env = project_copy
    fig = dst / "figures" / "fig02.png"
    original = fig.read_bytes()
    text = _slow_fig02(dst)
    proc = _make(dst, env, "figures/fig02.png")
    runs = dst / "build" / "runs"
    deadline = time.time() + 120
    while not list(runs.glob("*.ipynb")) and time.time() < deadline:  # wait until papermill is under way
        time.sleep(0.2)
    assert list(runs.glob("*.ipynb")), proc.communicate()
    time.sleep(2.0)
    assert proc.poll() is None, "the slowed run ended before it could be interrupted"
    os.killpg(proc.pid, sig)  # Ctrl-C, or kill -9, to make and everything it started
    out, err = proc.communicate(timeout=120)
    assert proc.returncode != 0, (out[-3000:], err[-3000:])
    assert fig.read_bytes() == original
    assert [p.name for p in fig.parent.iterdir() if p.name.startswith(".")] == []
    # The next run, on the original table, completes, and the same inputs give the same bytes.
    (dst / "data" / "kelly_experiments.csv").write_text(text)
    again = _make(dst, env, "figures/fig02.png")
    out, err = again.communicate(timeout=300)
    assert again.returncode == 0, err
    assert fig.read_bytes() == original


@pytest.mark.slow
def test_failed_figure_run_names_the_experiment_and_keeps_the_figure(project_copy):
    dst, env = project_copy
    table = dst / "data" / "kelly_experiments.csv"
    table.write_text(table.read_text().replace("fig02,Fig 2,\"single target, no obstacles\",0.2,",
                                               "fig02,Fig 2,\"single target, no obstacles\",-0.2,"))
    before = _snapshot(dst)
    proc = _make(dst, env, "figures/fig02.png")
    out, err = proc.communicate(timeout=300)
    assert proc.returncode != 0
    assert "experiment fig02 failed" in err      # its batch ran fig02 alone: the only stale figure
    assert "alpha must be > 0, got -0.2" in out + err
    assert _snapshot(dst) == before              # every figure and table as it was, fig02's included


@pytest.mark.slow
def test_a_second_make_figures_is_refused_while_one_runs(project_copy):
    dst, env = project_copy
    lock = dst / "build" / ".figures.lock"
    holder = subprocess.Popen(["flock", str(lock), "sleep", "60"], start_new_session=True)
    try:
        deadline = time.time() + 10
        while not lock.exists() and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(0.5)
        second = _make(dst, env, "figures")
        out, err = second.communicate(timeout=60)
        assert second.returncode != 0
        assert "another make figures is running in this tree" in err
    finally:
        os.killpg(holder.pid, signal.SIGKILL)
        holder.wait()


@pytest.mark.slow
def test_make_figures_kernels_draw_no_inline_previews(tmp_path):
    """The kernel make figures runs its notebooks in (IPYTHONDIR=build/ipython) has no figure
    formats: a figure shows as its text, and is not drawn again into the run's notebook."""
    subprocess.run(["make", "--no-print-directory", "build/ipython/profile_default/ipython_kernel_config.py"],
                   cwd=ROOT, check=True, capture_output=True)
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("%matplotlib inline\nimport matplotlib.pyplot as plt\n"
                                          "from matplotlib.figure import Figure"),
                nbformat.v4.new_code_cell("plt.plot([0, 1])\nfig = Figure()\nfig.add_subplot().plot([1, 0])\nfig")]
    nbformat.write(nb, tmp_path / "in.ipynb")

    def outputs(env):
        subprocess.run([sys.executable, "-m", "papermill", "-k", "python3", "--no-progress-bar", "--log-level",
                        "ERROR", str(tmp_path / "in.ipynb"), str(tmp_path / "out.ipynb")],
                       env=env, check=True, capture_output=True, timeout=120)
        return [sorted(o.get("data", {})) for o in nbformat.read(tmp_path / "out.ipynb", 4).cells[1].outputs]

    batch = dict(os.environ, IPYTHONDIR=str(ROOT / "build" / "ipython"))
    assert outputs(batch) == [["text/plain"], ["text/plain"]]
    plain = {k: v for k, v in os.environ.items() if k != "IPYTHONDIR"}
    assert outputs(plain) == [["image/png", "text/plain"], ["image/png", "text/plain"]]


def _batches() -> dict:
    """make figures' batches (`make batches`): name -> (notebook, the files it makes)."""
    out = subprocess.run(["make", "--no-print-directory", "-s", "batches"], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    return {name: (notebook, files) for name, notebook, *files in (line.split() for line in out.splitlines())}


BATCHES = _batches()


def test_the_batches_make_every_figure_once():
    """`make batches`, which the interrupt tests read, names every file make figures makes, once."""
    made = [f for _, files in BATCHES.values() for f in files]
    assert len(made) == len(set(made))
    committed = {str(p.relative_to(ROOT)) for p in (ROOT / "figures").iterdir()}
    assert {f for f in made if f.startswith("figures/")} == committed
    assert {f for f in made if f.startswith("data/")} == {"data/claim_support.csv", "data/claim_drivers.csv",
                                                          "data/claim_robustness.csv", "data/robot_support.csv"}


# Ctrl-C for every batch; a SIGTERM (what a CI runner's cancel sends) for one batch of each kind.
INTERRUPTS = [pytest.param(name, signal.SIGINT, id=f"{name}-ctrl-c") for name in BATCHES] + \
             [pytest.param(name, signal.SIGTERM, id=f"{name}-sigterm") for name in ("kelly_1", "support")]


@pytest.mark.slow
@pytest.mark.parametrize("batch, sig", INTERRUPTS)
def test_an_interrupted_batch_leaves_figures_and_data_as_they_were(project_copy, batch, sig):
    """Interrupted while its notebook runs, a batch leaves every file of figures/ and data/ as it was
    (its own, the other batches', the support study's tables), and nothing half-written beside them."""
    dst, env = project_copy
    notebook, files = BATCHES[batch]
    before = _snapshot(dst)
    os.utime(dst / notebook)                      # the batch's notebook changed: its figures are stale
    proc = _make(dst, env, files[0])
    run = dst / "build" / "runs" / f"{batch}.ipynb"
    deadline = time.time() + 180
    while not run.exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.1)
    assert run.exists(), proc.communicate()
    time.sleep(2.0)                               # the kernel is up and the notebook under way
    assert proc.poll() is None, f"the {batch} batch ended before it could be interrupted"
    os.killpg(proc.pid, sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode != 0, (out[-3000:], err[-3000:])
    assert _snapshot(dst) == before, err[-3000:]
    left = [p.name for folder in ("figures", "data") for p in (dst / folder).iterdir() if p.name.startswith(".")]
    assert left == []


def test_make_lab_works_on_copies_that_it_keeps(tmp_path):
    """`make lab` opens copies of the notebooks (build/lab/notebooks, here LAB=tmp): a student's edits
    stay in the copy, are kept by the next `make lab`, and FRESH=1 copies the committed notebook anew."""
    def copies(*extra):
        subprocess.run(["make", "--no-print-directory", "-s", "lab-copies", f"LAB={tmp_path}", *extra], cwd=ROOT,
                       check=True, capture_output=True)
    copies()
    made = sorted(p.name for p in (tmp_path / "notebooks").iterdir())
    assert made == sorted(p.name for p in (ROOT / "notebooks").glob("*.ipynb")) and "conftest.py" not in made
    edited = tmp_path / "notebooks" / "03_kelly_experiments.ipynb"
    edited.write_text(edited.read_text().replace("experiment: str = \\\"all\\\"", "experiment: str = \\\"fig03\\\""))
    committed = (ROOT / "notebooks" / "03_kelly_experiments.ipynb").read_text()
    assert edited.read_text() != committed
    copies()
    assert edited.read_text() != committed                 # kept
    copies("FRESH=1")
    assert edited.read_text() == committed                 # afresh, on request
