# varp-report: the two commands a new user needs are `make figures` and `make test`.
#
#   make setup      build .venv from environment.txt (once; a stamp makes a second run a no-op)
#   make figures    regenerate every figure through papermill (incremental, on every core)
#   make test       the quick suite: unit tests and doctests of varp, then nbval over the notebooks
#   make check      everything CI runs: make test, the slow tests (builds, interrupts, full fuzzing),
#                   make figures byte for byte against the committed files, and make test-html
#   make html       the web edition: a static site of the notebooks, the gallery of Figures 2-20, the
#                   claims and the tables, in build/html (sources laid out in build/site-src)
#   make test-html  build the web edition, then open every page in headless Chromium (tests/browser)
#   make notebooks  re-execute the committed notebooks in place (refreshes the outputs nbval checks)
#   make lab        JupyterLab on copies of the notebooks (build/lab; the explorers' sliders), at http://127.0.0.1:8888/lab
#   make clean      remove what the build made (build/ but make lab's copies, caches; not .venv: see distclean)

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# Notebooks run in their own folder under both papermill and nbval, so relative paths agree.
PAPERMILL := $(VENV)/bin/papermill --cwd notebooks --no-progress-bar --log-level WARNING
export PYDEVD_DISABLE_FILE_VALIDATION := 1
export SOURCE_DATE_EPOCH := 0
# numpy picks its SIMD kernels at run time; its AVX-512 ones (exp, log, sin, ...) round some results
# differently from the AVX2 ones, and a figure that draws a potential surface or a chaotic run keeps
# those last bits. Capping numpy at AVX2 (x86-64-v3) gives the same bytes on every x86-64 machine
# that has AVX2 (a name the machine lacks is ignored).
export NPY_DISABLE_CPU_FEATURES := X86_V4 AVX512_ICL AVX512_SPR
# OpenBLAS (numpy's and scipy's BLAS: matmul, dot, norms) picks its kernels by CPU at run time too, and
# on an AVX-512 Xeon its SkylakeX kernels sum in another order than on an AMD EPYC (whose Zen kernels are
# OpenBLAS's Haswell ones): fig20.pdf's sphere image and numerics_convergence.png came out different
# there. Haswell's kernels (AVX2) on every x86-64 machine give the same bytes (measured 2026-12-21 on the
# Xeon against the figures the EPYC made).
export OPENBLAS_CORETYPE := Haswell
# Notebooks run by make (figures, tests) show no progress bars.
export VARP_BATCH := 1

.PHONY: all setup figures all-figures batches test check html test-html notebooks lab lab-copies clean distclean
all: figures

# ---------------------------------------------------------------- environment
# uv builds .venv from the pins in about half a minute (pip takes two): pip installs uv (itself pinned)
# into a bootstrap venv, and varp/uv_install.py hands uv the package index settings pip has here
# (uv does not read pip's), then `uv pip sync` makes .venv hold exactly environment.txt's pins, each
# module compiled to bytecode (this machine sets PYTHONDONTWRITEBYTECODE, and a venv without .pyc
# files imports the stack twice as slowly). Where uv cannot be had, pip builds it, as before.
UV_VERSION := 0.13.15
BOOTSTRAP := build/bootstrap
setup: $(STAMP)
$(STAMP): environment.txt
	@echo "==> building $(VENV) from environment.txt"
	@start=$$(date +%s.%N); \
	if { test -x $(BOOTSTRAP)/bin/uv || { $(PYTHON) -m venv $(BOOTSTRAP) \
	       && $(BOOTSTRAP)/bin/python -m pip install --quiet --disable-pip-version-check uv==$(UV_VERSION); }; } \
	     && UV_PYTHON_DOWNLOADS=never $(BOOTSTRAP)/bin/uv venv --quiet --allow-existing --python $(PYTHON) $(VENV) \
	     && VIRTUAL_ENV=$(CURDIR)/$(VENV) UV_PYTHON_DOWNLOADS=never $(BOOTSTRAP)/bin/python -I varp/uv_install.py \
	          $(BOOTSTRAP)/bin/uv pip sync --quiet --compile-bytecode environment.txt; then \
	  echo "    $(VENV) built by uv $(UV_VERSION) in $(call seconds_since,$$start) s"; \
	else \
	  echo "make setup: uv could not be had or failed (above); building $(VENV) with pip instead (about two minutes)" >&2; \
	  test -x $(PY) || $(PYTHON) -m venv $(VENV); \
	  $(PY) -m ensurepip --upgrade >/dev/null 2>&1 || true; \
	  $(PY) -m pip install --quiet --disable-pip-version-check -r environment.txt 2>&1 | { grep -v "^WARNING: Location" || true; }; \
	  $(PY) -m compileall -q -j 0 $(VENV)/lib > /dev/null || true; \
	fi
	@# Makes `import varp` work in the venv (kernels, papermill, pytest) without packaging it; not
	@# from a copy of the project that borrows another's venv through a symlink (tests/test_build.py).
	@test -L $(VENV) || echo "$(CURDIR)" > "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/varp-report.pth"
	@touch $@

# ---------------------------------------------------------------- figures
# Each table row is split into build/params/<table>/<id>.json, rewritten only when the row changed,
# so editing one row reruns only that row's figure (see run_batch below).
# Each notebook depends on the shared core (varp/*.py) and on every module of the parts it uses, so
# these lists follow the package's folders and cannot drift from the imports.
CORE_SRC := $(wildcard varp/*.py) varp/report.mplstyle data/metric_settings.csv data/claim_kinds.csv data/claim_readings.csv
# Every figure is declared once, in data/figures.csv (the manifest): its notebook, its batch, the tables
# behind it. $(call manifest_ids,BATCH) names a batch's figures in the manifest's order, and
# $(call manifest_pngs,BATCH) their PNG files.
MANIFEST := data/figures.csv
manifest_ids = $(shell awk -F, '!/^\#/ && $$1 != "figure" && $$3 == "$(1)" {print $$1}' $(MANIFEST))
manifest_pngs = $(addprefix figures/,$(addsuffix .png,$(call manifest_ids,$(1))))
# Notebook 03 also runs the explorers (which import the S^2 parts) and the placement study.
KELLY_SRC := $(CORE_SRC) $(wildcard varp/kelly/*.py varp/explorers/*.py varp/manifolds/*.py varp/mvarp/*.py) \
             varp/studies/placement.py data/kelly_claims.csv
KELLY_NB := notebooks/03_kelly_experiments.ipynb
KELLY_IDS := $(call manifest_ids,kelly)
# Each of the paper's figures (Figs 2-14 here, 15-20 below) is a PNG and a vector PDF for print:
# $(call paper_figs,IDS) names both files of each id.
paper_figs = $(1:%=figures/%.png) $(1:%=figures/%.pdf)
KELLY_FIGS := $(call paper_figs,$(KELLY_IDS))

# The swarm notebook makes all its figures in one run (its rows are one study, not one figure each):
# the committed notebook runs CI-sized scans and a 12 x 12 diagram, `make figures` the full size.
SWARM_SRC := $(CORE_SRC) $(wildcard varp/swarm/*.py) varp/studies/adaptive.py varp/studies/swarm_scans.py data/swarm_claims.csv
SWARM_NB := notebooks/01_levine_swarm.ipynb
SWARM_FIGS := $(call manifest_pngs,swarm)

SPHERE_SRC := $(CORE_SRC) $(wildcard varp/manifolds/*.py varp/mvarp/*.py varp/explorers/*.py varp/kelly/*.py) \
              data/sphere_claims.csv
SPHERE_NB := notebooks/04_sphere_mvarp.ipynb
SPHERE_IDS := $(call manifest_ids,sphere)
SPHERE_PANELS := $(shell awk -F, '!/^\#/ && $$1 != "figure" && $$3 == "sphere" {print $$5}' $(MANIFEST))
SPHERE_FIGS := $(call paper_figs,$(SPHERE_IDS))

# Notebook 05 (integrators) and 06 (maps) each make their figures in one run.
STUDY_SRC := $(CORE_SRC) $(wildcard varp/kelly/*.py varp/manifolds/*.py varp/mvarp/*.py varp/studies/*.py) \
             data/kelly_experiments.csv data/sphere_experiments.csv
NUMERICS_SRC := $(STUDY_SRC) data/kelly_claims.csv data/sphere_claims.csv
NUMERICS_NB := notebooks/05_numerical_study.ipynb
NUMERICS_FIGS := $(call manifest_pngs,numerics)
MAPS_SRC := $(STUDY_SRC) data/maps.csv data/corridor_claims.csv
MAPS_NB := notebooks/06_maps.ipynb
MAPS_FIGS := $(call manifest_pngs,maps)
# Notebook 07 (the support study) also writes its three tables into data/.
SUPPORT_SRC := $(NUMERICS_SRC) data/unstated_priors.csv $(wildcard varp/fleets/*.py varp/swarm/*.py)   # support.py imports the fleets
SUPPORT_NB := notebooks/07_unstated_parameters.ipynb
SUPPORT_FIGS := $(call manifest_pngs,support)
SUPPORT_DATA := data/claim_support.csv data/claim_drivers.csv data/claim_robustness.csv
SUPPORT_PARAMS := -p draws 200 -p robustness_draws 50 -p profile_study False -p write_dir ../build/staging/support

# Notebook 08 (fleets) makes its figures in one run; `make figures` re-judges 30 formations per fleet.
FLEET_SRC := $(CORE_SRC) $(wildcard varp/kelly/*.py varp/manifolds/*.py varp/mvarp/*.py varp/fleets/*.py varp/swarm/*.py) \
             varp/studies/support.py data/unstated_priors.csv $(wildcard data/fleet_*.csv data/sphere_fleet_*.csv)
FLEET_NB := notebooks/08_cooperative_varp.ipynb
FLEET_FIGS := $(call manifest_pngs,fleets)

# Notebook 09 (SO(3) and the energy analysis) makes its one figure in one run.
LIE_SRC := $(CORE_SRC) $(wildcard varp/kelly/*.py varp/manifolds/*.py varp/mvarp/*.py varp/attitude/*.py) \
           varp/studies/energy.py data/sphere_experiments.csv data/kelly_experiments.csv \
           $(wildcard data/attitude_*.csv data/energy_*.csv)
LIE_NB := notebooks/09_lie_groups_and_energy.ipynb
LIE_FIGS := $(call manifest_pngs,lie)

# Notebook 10 (the robot as built) makes its figures and data/robot_support.csv in one run: make figures
# draws the unstated values 50 times per machine and maps Fig 3 on 24 x 24 points (the committed notebook
# 4 draws and 8 x 8, and checks its verdicts at our values against the committed table).
ROBOT_SRC := $(CORE_SRC) $(wildcard varp/kelly/*.py varp/manifolds/*.py varp/mvarp/*.py varp/fleets/*.py \
             varp/swarm/*.py varp/studies/*.py) data/kelly_experiments.csv data/kelly_claims.csv data/unstated_priors.csv \
             data/robot_experiments.csv data/robot_claims.csv $(wildcard data/fleet_*.csv)
ROBOT_NB := notebooks/10_robot_as_built.ipynb
ROBOT_FIGS := $(call manifest_pngs,robot)
ROBOT_DATA := data/robot_support.csv
ROBOT_PARAMS := -p draws 50 -p map_points 24 -p write_dir ../build/staging/robot

# Longest first, so that `make -j2` keeps both cores busy to the end (benchmarks/build.py measures
# each batch; docs/developers.md, "How make figures works": support 140 s, swarm 105, maps 45, fleets 38,
# each Kelly batch 33, numerics 21, lie 11, each sphere batch 10; fresh clone, 2026-12-21).
FIGURES := $(SUPPORT_FIGS) $(SWARM_FIGS) $(MAPS_FIGS) $(ROBOT_FIGS) $(FLEET_FIGS) $(KELLY_FIGS) $(NUMERICS_FIGS) $(LIE_FIGS) $(SPHERE_FIGS)
# One `make figures` at a time in a tree: a second one, started while the first runs, stops at once
# with a clear message instead of racing it for the same staging folders.
FIGURES_LOCK := build/.figures.lock
# `make figures` uses every core unless told otherwise (`make -j1 figures` gives the same bytes).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
figures: | $(STAMP)
	@mkdir -p build
	@rc=0; flock -n -E 75 $(FIGURES_LOCK) $(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(JOBS)) \
	  all-figures || rc=$$?; \
	  if [[ $$rc == 75 ]]; then echo "make figures: another make figures is running in this tree" \
	    "(it holds $(FIGURES_LOCK)); wait for it to finish" >&2; fi; exit $$rc
all-figures: $(FIGURES)

# Every batch writes figures/ and data/ only by its final moves (from build/staging), each a rename of
# a whole file, so make must never delete one: without this, an interrupted or failed grouped recipe
# (&:) has GNU make delete the committed files of its group (.DELETE_ON_ERROR, make 4.3), tables in
# data/ included.
.PRECIOUS: $(FIGURES) $(SUPPORT_DATA) $(ROBOT_DATA)

# `make batches`: one line per batch of make figures, its name, its notebook and the files it makes
# (tests/test_build.py interrupts each one; each batch's recipe is below).
batches:
	@echo "kelly_1 $(KELLY_NB) $(call paper_figs,$(KELLY_BATCH_1))"
	@echo "kelly_2 $(KELLY_NB) $(call paper_figs,$(KELLY_BATCH_2))"
	@echo "sphere_1 $(SPHERE_NB) $(call paper_figs,$(SPHERE_BATCH_1))"
	@echo "sphere_2 $(SPHERE_NB) $(call paper_figs,$(SPHERE_BATCH_2))"
	@echo "swarm $(SWARM_NB) $(SWARM_FIGS)"
	@echo "numerics $(NUMERICS_NB) $(NUMERICS_FIGS)"
	@echo "support $(SUPPORT_NB) $(SUPPORT_FIGS) $(SUPPORT_DATA)"
	@echo "fleets $(FLEET_NB) $(FLEET_FIGS)"
	@echo "lie $(LIE_NB) $(LIE_FIGS)"
	@echo "maps $(MAPS_NB) $(MAPS_FIGS)"
	@echo "robot $(ROBOT_NB) $(ROBOT_FIGS) $(ROBOT_DATA)"

# make figures' notebook runs draw no inline copies of their figures: a kernel configured with no
# figure formats shows a figure as its one-line text, instead of drawing it once more (twice, with
# bbox_inches="tight") into build/runs/, which nobody reads. The PNGs and PDFs saved in figures/ are
# the result; the committed notebooks, `make notebooks`, `make test` and `make lab` keep their previews.
BATCH_IPYTHON := build/ipython
BATCH_KERNEL := IPYTHONDIR=$(CURDIR)/$(BATCH_IPYTHON)
BATCH_CONFIG := $(BATCH_IPYTHON)/profile_default/ipython_kernel_config.py
$(BATCH_CONFIG): Makefile
	@mkdir -p $(@D)
	@echo "c.InlineBackend.figure_formats = set()   # written by make: no inline previews in make figures" > $@

# The numba loops that several notebooks share, compiled once, two parts side by side, before those
# notebooks run (varp/warm.py): they then load them from numba's cache instead of each compiling them
# again after a change. The swarm notebook shares none, and starts beside it.
COMPILED := build/.compiled
$(COMPILED): $(shell find varp -name '*.py') | $(STAMP)
	@mkdir -p $(@D)
	@$(PY) -m varp.warm kelly & pid=$$!; rc=0; $(PY) -m varp.warm sphere || rc=$$?; \
	  wait $$pid || rc=$$?; exit $$rc
	@touch $@
# What every notebook run of make figures needs first (order-only: none of them makes a figure stale).
RUNNER := $(STAMP) $(COMPILED) $(BATCH_CONFIG)

build/params/kelly/.split: data/kelly_experiments.csv $(MANIFEST) $(CORE_SRC) varp/kelly/setups.py | $(STAMP)
	$(PY) -m varp split $< $(@D)
	@touch $@
$(KELLY_IDS:%=build/params/kelly/%.json): build/params/kelly/.split ;

# The figures of a table are made in two batches (every other row), so that `make -j2` runs them side
# by side. A batch reruns only its stale figures (older than their rows' files in build/params/, than
# the notebook or than its sources), all in one papermill run: one kernel start and one round of
# imports for all of them, instead of one per figure. Each run writes into build/staging/<batch>/;
# the PNGs are moved into figures/ only when the whole run (claims included) succeeded, so a failed
# or interrupted run leaves the committed figures as they were.
#
# $(call run_batch,NAME,NOTEBOOK,IDS,SOURCES[,EXTRA]), with the target-specific PARAMS (the files of
# an id's rows, % standing for the id).
# $(call seconds_since,START): the seconds since START (a `date +%s.%N`), for a batch's `<==` line.
seconds_since = $$(date +%s.%N | awk -v s=$(1) '{printf "%.1f", $$1 - s}')

define run_batch
	@stale=$$(for id in $(3); do f=figures/$$id.png; \
	  if [[ ! -e $$f || ! -e figures/$$id.pdf || -n $$(find $(subst %,$$id,$(PARAMS)) $(2) $(4) -newer $$f -print -quit 2>/dev/null) ]]; \
	  then echo $$id; fi; done | tr '\n' ' '); stale=$${stale% }; \
	if [[ -z $$stale ]]; then exit 0; fi; \
	echo "==> figures of $$stale ($(2))"; start=$$(date +%s.%N); \
	rm -rf build/staging/$(1) && mkdir -p build/staging/$(1) build/runs; \
	$(BATCH_KERNEL) $(PAPERMILL) $(2) build/runs/$(1).ipynb -p experiment "$$stale" -p figures_dir ../build/staging/$(1) $(5) \
	  || { echo "make figures: experiment $$stale failed; the figures are unchanged (see build/runs/$(1).ipynb)" >&2; \
	       exit 1; }; \
	for id in $$stale; do mv -f build/staging/$(1)/$$id.pdf figures/$$id.pdf; \
	  mv -f build/staging/$(1)/$$id.png figures/$$id.png; done; \
	rm -rf build/staging/$(1); \
	echo "<== $(1): $$(wc -w <<< "$$stale") figures in $(call seconds_since,$$start) s"
endef

KELLY_BATCH_1 := $(shell awk -F, '!/^\#/ && $$1 != "figure" && $$3 == "kelly" {if (n++ % 2 == 0) print $$1}' $(MANIFEST))
KELLY_BATCH_2 := $(filter-out $(KELLY_BATCH_1),$(KELLY_IDS))
$(call paper_figs,$(KELLY_BATCH_1)) &: PARAMS = build/params/kelly/%.json
$(call paper_figs,$(KELLY_BATCH_1)) &: $(KELLY_BATCH_1:%=build/params/kelly/%.json) $(KELLY_NB) $(KELLY_SRC) | $(RUNNER)
	$(call run_batch,kelly_1,$(KELLY_NB),$(KELLY_BATCH_1),$(KELLY_SRC))
$(call paper_figs,$(KELLY_BATCH_2)) &: PARAMS = build/params/kelly/%.json
$(call paper_figs,$(KELLY_BATCH_2)) &: $(KELLY_BATCH_2:%=build/params/kelly/%.json) $(KELLY_NB) $(KELLY_SRC) | $(RUNNER)
	$(call run_batch,kelly_2,$(KELLY_NB),$(KELLY_BATCH_2),$(KELLY_SRC))

# The sphere table has one row per panel (fig15a ... fig15d); a figure depends on its panels' rows.
build/params/sphere/.split: data/sphere_experiments.csv $(MANIFEST) $(CORE_SRC) varp/mvarp/setups.py | $(STAMP)
	$(PY) -m varp split $< $(@D)
	@touch $@
$(SPHERE_PANELS:%=build/params/sphere/%.json): build/params/sphere/.split ;

# A figure's rows are its panels' (fig15a ... fig15d), or its own (fig16).
SPHERE_BATCH_1 := $(wordlist 1,3,$(SPHERE_IDS))
SPHERE_BATCH_2 := $(filter-out $(SPHERE_BATCH_1),$(SPHERE_IDS))
sphere_rows_of = $(addprefix build/params/sphere/,$(addsuffix .json,$(shell awk -F, '!/^\#/ && $$1 == "$(1)" {print $$5}' $(MANIFEST))))
$(call paper_figs,$(SPHERE_BATCH_1)) &: PARAMS = build/params/sphere/%[a-z].json build/params/sphere/%.json
$(call paper_figs,$(SPHERE_BATCH_1)) &: $(foreach f,$(SPHERE_BATCH_1),$(call sphere_rows_of,$(f))) $(SPHERE_NB) \
                                     $(SPHERE_SRC) | $(RUNNER)
	$(call run_batch,sphere_1,$(SPHERE_NB),$(SPHERE_BATCH_1),$(SPHERE_SRC))
$(call paper_figs,$(SPHERE_BATCH_2)) &: PARAMS = build/params/sphere/%[a-z].json build/params/sphere/%.json
$(call paper_figs,$(SPHERE_BATCH_2)) &: $(foreach f,$(SPHERE_BATCH_2),$(call sphere_rows_of,$(f))) $(SPHERE_NB) \
                                     $(SPHERE_SRC) | $(RUNNER)
	$(call run_batch,sphere_2,$(SPHERE_NB),$(SPHERE_BATCH_2),$(SPHERE_SRC))

# $(call run_group,NAME,NOTEBOOK,FIGURES[,EXTRA[,DATA]]): one papermill run that makes several figures
# (and the data/ tables DATA, which the notebook writes into the same staging folder).
define run_group
	@echo "==> $(1) figures ($(2))"
	@rm -rf build/staging/$(1) && mkdir -p build/staging/$(1) build/runs && date +%s.%N > build/.started.$(1)
	@$(BATCH_KERNEL) $(PAPERMILL) $(2) build/runs/$(1).ipynb -p figures_dir ../build/staging/$(1) $(4) \
	  || { echo "make figures: the $(1) notebook failed; its figures are unchanged (see build/runs/$(1).ipynb)" >&2; exit 1; }
	@for f in $(3); do test -f build/staging/$(1)/$$(basename $$f) \
	  || { echo "make figures: the $(1) notebook did not make $$f" >&2; exit 1; }; done
	@for f in $(5); do test -f build/staging/$(1)/$$(basename $$f) \
	  || { echo "make figures: the $(1) notebook did not write $$f" >&2; exit 1; }; done
	@mv -f $(3:figures/%=build/staging/$(1)/%) figures/
	@$(if $(5),mv -f $(5:data/%=build/staging/$(1)/%) data/)
	@rm -rf build/staging/$(1)
	@echo "<== $(1): $(words $(3) $(5)) files in $(call seconds_since,$$(cat build/.started.$(1))) s"; \
	  rm -f build/.started.$(1)
endef

$(SWARM_FIGS) &: data/swarm_experiments.csv $(SWARM_NB) $(SWARM_SRC) | $(STAMP) $(BATCH_CONFIG)
	$(call run_group,swarm,$(SWARM_NB),$(SWARM_FIGS),-p full_size True)

$(NUMERICS_FIGS) &: $(NUMERICS_NB) $(NUMERICS_SRC) | $(RUNNER)
	$(call run_group,numerics,$(NUMERICS_NB),$(NUMERICS_FIGS))

# 200 draws of the unstated values and 50 of the +-5 % study per model (the committed notebook reads
# the tables this writes; tests/test_claims.py runs it with 2 draws).
$(SUPPORT_FIGS) $(SUPPORT_DATA) &: $(SUPPORT_NB) $(SUPPORT_SRC) | $(RUNNER)
	$(call run_group,support,$(SUPPORT_NB),$(SUPPORT_FIGS),$(SUPPORT_PARAMS),$(SUPPORT_DATA))

$(FLEET_FIGS) &: $(FLEET_NB) $(FLEET_SRC) | $(RUNNER)
	$(call run_group,fleets,$(FLEET_NB),$(FLEET_FIGS),-p support_draws 30)

$(ROBOT_FIGS) $(ROBOT_DATA) &: $(ROBOT_NB) $(ROBOT_SRC) | $(RUNNER)
	$(call run_group,robot,$(ROBOT_NB),$(ROBOT_FIGS),$(ROBOT_PARAMS),$(ROBOT_DATA))

$(LIE_FIGS) &: $(LIE_NB) $(LIE_SRC) | $(RUNNER)
	$(call run_group,lie,$(LIE_NB),$(LIE_FIGS))

# The full-size maps (100 x 100), adaptive; the committed notebook runs CI-sized 24 x 24 grids and
# compares them with brute force (benchmarks/maps.py does that at full size).
$(MAPS_FIGS) &: $(MAPS_NB) $(MAPS_SRC) | $(RUNNER)
	$(call run_group,maps,$(MAPS_NB),$(MAPS_FIGS),-p full_size True -p compare_brute_force False)

# ---------------------------------------------------------------- tests
# `make test`, the contributors' suite: the unit tests and doctests of varp, and nbval re-executing
# every notebook against its stored text outputs, on every core (`make test JOBS=1` for one): a test
# module, or a notebook with its kernel, stays on one worker (--dist loadscope), so a notebook's
# cells run in order in one kernel. nbval's kernels draw no inline previews (make figures' kernel,
# IPYTHONDIR=build/ipython) and notebooks/conftest.py gives each notebook figures_dir = None, as
# papermill would: no figure is drawn or written that no test reads, and every text output is
# compared. Tests marked `slow` are left to `make check`. PYTEST_ARGS adds options
# (`make test PYTEST_ARGS=--durations=30`).
PYTEST := $(PY) -m pytest -p no:cacheprovider -q
PYTEST_ARGS ?=
test: $(STAMP) $(BATCH_CONFIG)
	$(BATCH_KERNEL) $(PYTEST) -n $(JOBS) --dist loadscope -m "not slow" tests --ignore=tests/browser \
	  --doctest-modules varp --nbval --nbval-current-env --nbval-cell-timeout=900 notebooks $(PYTEST_ARGS)

# `make check`, everything CI runs (.ci/run): `make test`; the slow tests (make in copies of the
# project: interrupts of every batch, failures, concurrent builds) and the fuzzing at full size
# (VARP_FUZZ_EXAMPLES examples per parameter); `make figures`, whose figures and tables must be the
# committed ones byte for byte; then the web edition in headless Chromium (needs Debian's chromium).
FUZZ_EXAMPLES ?= 60
check: $(STAMP)
	@$(MAKE) --no-print-directory test
	$(BATCH_KERNEL) VARP_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) $(PYTEST) -n $(JOBS) --dist loadscope -m "not slow" \
	  tests/test_fuzz.py $(PYTEST_ARGS)
	$(BATCH_KERNEL) $(PYTEST) -n $(JOBS) -m slow tests --ignore=tests/browser $(PYTEST_ARGS)
	@$(MAKE) --no-print-directory figures
	@if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then \
	  changed=$$(git status --porcelain figures/ data/); \
	  if [[ -n $$changed ]]; then echo "make check: make figures changed files of figures/ or data/ (the" \
	    "committed figures are not what the code makes, or are not committed yet):" >&2; echo "$$changed" >&2; exit 1; fi; \
	  echo "make check: figures/ and data/ are byte-identical to what make figures makes"; fi
	@$(MAKE) --no-print-directory test-html

# ---------------------------------------------------------------- the web edition
# The committed notebooks as they are (nothing is executed), with pages generated from data/ and
# figures/ (varp/web); Sphinx builds build/site-src into a clean build/html. Reads data/, figures/
# and notebooks/, writes only build/. The browser test needs Debian's Chromium (/usr/bin/chromium).
html: $(STAMP)
	$(PY) -m varp.web build/html

test-html: html
	$(PY) -m pytest -p no:cacheprovider -q tests/browser

# ---------------------------------------------------------------- notebooks (developers)
NOTEBOOKS := $(sort $(wildcard notebooks/*.ipynb))
STRIP := $(VENV)/bin/nbstripout --keep-output --keep-count \
  --extra-keys "metadata.papermill cell.metadata.papermill cell.metadata.execution metadata.widgets"
notebooks: $(STAMP)
	@mkdir -p build/executed
	@for nb in $(NOTEBOOKS); do \
	  echo "==> executing $$nb"; \
	  out=build/executed/$$(basename $$nb); \
	  $(PAPERMILL) $$nb $$out; \
	  $(STRIP) $$out; \
	  mv -f $$out $$nb; \
	done

# JupyterLab on this machine only, at LAB_PORT (jupyter prints the URL with its token to open), on
# copies of the notebooks in build/lab/notebooks (`make lab-copies`): JupyterLab saves as one edits, and
# a student's edits must never reach notebooks/, which nbval checks. A copy is made once and then kept,
# edits and all (`make clean` keeps build/lab too); `make lab FRESH=1` copies the committed notebooks
# afresh over them. Only the notebooks are copied (no conftest.py). Its kernels run without VARP_BATCH,
# so the explorers of notebooks 03-04 show their sliders and long sweeps their progress bars. As root (a
# container, a classroom VM) JupyterLab refuses to start unless told --allow-root.
LAB_PORT ?= 8888
LAB := build/lab
FRESH ?=
lab-copies:
	@mkdir -p $(LAB)/notebooks
	@for nb in $(NOTEBOOKS); do copy=$(LAB)/notebooks/$$(basename $$nb); \
	  if [[ ! -e $$copy || -n "$(FRESH)" ]]; then cp $$nb $$copy; fi; done
lab: lab-copies | $(STAMP)
	@echo "==> JupyterLab on copies of the notebooks in $(LAB)/notebooks (edits stay there; make lab FRESH=1" \
	  "copies the committed ones afresh): open http://127.0.0.1:$(LAB_PORT)/lab with the token in the URL" \
	  "it prints below (Ctrl-C twice stops it)"
	env -u VARP_BATCH $(VENV)/bin/jupyter lab $(LAB)/notebooks --ServerApp.ip=127.0.0.1 --ServerApp.port=$(LAB_PORT) \
	  --ServerApp.open_browser=False $$([[ $$(id -u) == 0 ]] && echo --allow-root)

clean:   # all of build/ but the students' notebooks of make lab (build/lab; distclean removes them too)
	@if [[ -d build ]]; then find build -mindepth 1 -maxdepth 1 ! -name lab -exec rm -rf {} +; fi
	rm -rf .pytest_cache .hypothesis
	find . -name __pycache__ -prune -not -path "./$(VENV)/*" -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV) build
