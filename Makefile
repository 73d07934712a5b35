# flutterlab: the two commands of the README are `make book` and `make test`.
# Both create .venv from environment.txt when it is absent; after that, neither needs the network.
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
# Each notebook's source is its MyST text file (jupytext); the paired .ipynb holds the executed
# outputs that nbval checks, and tests/test_notebook_sources.py fails when the two drift apart.
SOURCES := $(sort $(wildcard notebooks/[0-9]*.md))
NOTEBOOKS := $(SOURCES:.md=.ipynb)
STAMP := $(VENV)/.installed
# The flutter sweeps solve stacks of small dense eigenproblems, for which BLAS threads only
# add synchronisation (measured: 0.8 s on one thread, 7.6 s on two under load).
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1
# The tests run on one process per core, at most four (each holds the whole stack, a few hundred
# MB). pytest-xdist gives each process whole test files (--dist loadfile): a module's fixtures are
# built once, and a notebook's cells run in order on one kernel. TEST_PROCESSES=0 runs them in
# this process, one after another.
TEST_PROCESSES ?= auto
XDIST := -n $(TEST_PROCESSES) --maxprocesses 4 --dist loadfile

.PHONY: all venv book book-committed notebooks test suite pytest nbval inputs reproduction check-pages portability portable-checks generate check-generated clean

all: test

$(STAMP): environment.txt pyproject.toml
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "need $(PYTHON) (or set PYTHON=...)"; exit 1; }
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r environment.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	touch $(STAMP)

venv: $(STAMP)

# Execute every notebook's text source from scratch with papermill on its default parameters,
# into book/executed/ (the book's copies); results land in results/.
book: $(STAMP)
	@mkdir -p book/executed results
	@for src in $(SOURCES); do \
	  echo "papermill $$src"; \
	  $(PY) notebooks/_run.py --defaults $$src book/executed/$$(basename $${src%.md}).ipynb || exit 1; \
	done
	$(VENV)/bin/jupyter-book build book --warningiserror --keep-going --quiet
	@echo "The book is at $(CURDIR)/book/_build/html/index.html"

# The book from the committed executed notebooks (notebooks/*.ipynb, the outputs nbval re-executes
# and checks in make test), without executing them again: what check-pages renders when no book
# has been built. make book is the one that executes.
book-committed: $(STAMP)
	@mkdir -p book/executed
	cp $(NOTEBOOKS) book/executed/
	$(VENV)/bin/jupyter-book build book --warningiserror --keep-going --quiet

# Write each committed .ipynb afresh from its text source and execute it (its outputs are what
# nbval checks). Written afresh, not merged with the old .ipynb: jupytext's --update keeps the old
# cells' tags.
notebooks: $(STAMP)
	@for src in $(SOURCES); do \
	  echo "papermill $$src -> $${src%.md}.ipynb"; \
	  $(PY) notebooks/_run.py --defaults $$src $${src%.md}.ipynb || exit 1; \
	done

pytest: $(STAMP)
	$(PY) -m pytest -q $(XDIST) tests --ignore=tests/test_reproduction.py --ignore=tests/test_notebook_inputs.py

# Every notebook on input sets other than its defaults (tests/data/), into temporary directories.
inputs: $(STAMP)
	$(PY) -m pytest -q $(XDIST) -p no:cacheprovider tests/test_notebook_inputs.py

# The unit tests and the notebook runs on other inputs in one run (make pytest, then make inputs),
# so that the processes share out both.
suite: $(STAMP)
	$(PY) -m pytest -q $(XDIST) tests --ignore=tests/test_reproduction.py

# The summary notebooks (99_*) read what the others write to results/: they run after them.
SUMMARY_NOTEBOOKS = $(filter notebooks/99_%,$(NOTEBOOKS))
TABLE_NOTEBOOKS = $(filter-out $(SUMMARY_NOTEBOOKS),$(NOTEBOOKS))
NBVAL := -p no:cacheprovider --nbval-lax --nbval-sanitize-with ../tests/nbval_sanitize.cfg

nbval: $(STAMP)
	@if [ -n "$(TABLE_NOTEBOOKS)" ]; then \
	  cd notebooks && ../$(PY) -m pytest -q $(XDIST) $(NBVAL) $(notdir $(TABLE_NOTEBOOKS)) || exit 1; \
	fi
	@if [ -n "$(SUMMARY_NOTEBOOKS)" ]; then \
	  cd notebooks && ../$(PY) -m pytest -q $(NBVAL) $(notdir $(SUMMARY_NOTEBOOKS)); \
	fi

# After nbval has executed the notebooks, their results/*.csv are checked against the paper.
reproduction: $(STAMP)
	FLUTTERLAB_REQUIRE_RESULTS=1 $(PY) -m pytest -q tests/test_reproduction.py

# Every page of the book in headless Chromium: fails on a MathJax error or a page wider than 1280 px
# (builds the book from the committed notebooks first if it is not built). Skipped, with a note, where Chromium is not installed (Debian: apt-get install chromium).
check-pages: $(STAMP)
	@if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then \
	  echo "check-pages skipped: no chromium (install Debian's package: apt-get install chromium)"; \
	else \
	  { [ -f book/_build/html/index.html ] || $(MAKE) --no-print-directory book-committed; } && \
	  $(PY) book/check_pages.py book/_build/html; \
	fi

test: suite nbval reproduction check-pages

# The numerically sensitive part of the suite (the solvers' tests, nbval on every notebook, the
# reproduction checks on what nbval wrote) on other arithmetic than this machine's defaults: two
# other OpenBLAS kernels, the first with two BLAS threads, the second with numpy's AVX2/AVX-512
# dispatch off (baseline x86-64-v2; ignored where numpy is built for another architecture). Two
# settings, not three, to keep it with make test within CI's 15 minutes on 2 cores. A checked digit
# that moves here was never determined by the method (book: "Reproducibility", running chapter).
# The first setting's two BLAS threads take the cores, so its tests run in one process (two test
# processes of two spinning OpenBLAS threads each on two cores slow each other down); the second,
# on one BLAS thread, spreads its tests over the cores as make test does.
PORTABLE_TESTS := $(wildcard tests/test_flutter_*.py) $(wildcard tests/test_fem_*.py) tests/test_modes.py \
  tests/test_sensitivity.py tests/test_uncertainty.py tests/test_paper_iabse.py tests/test_paper_studies.py
PORTABILITY_SETTINGS := "OPENBLAS_CORETYPE=Sandybridge OPENBLAS_NUM_THREADS=2 TEST_PROCESSES=0" \
  "OPENBLAS_CORETYPE=Prescott OPENBLAS_NUM_THREADS=1 NPY_DISABLE_CPU_FEATURES=X86_V3,X86_V4,AVX512_ICL,AVX512_SPR"

portability: $(STAMP)
	@for setting in $(PORTABILITY_SETTINGS); do \
	  echo "== portability: $$setting"; \
	  env $$setting $(MAKE) --no-print-directory portable-checks || exit 1; \
	done

portable-checks: $(STAMP)
	@$(PY) -c "import os, numpy; print('  BLAS kernel', os.environ.get('OPENBLAS_CORETYPE', 'default'), '| BLAS threads', os.environ.get('OPENBLAS_NUM_THREADS'), '| numpy SIMD off:', os.environ.get('NPY_DISABLE_CPU_FEATURES', 'none'))"
	$(PY) -m pytest -q $(XDIST) -p no:cacheprovider $(PORTABLE_TESTS)
	$(MAKE) --no-print-directory nbval reproduction

generate: $(STAMP)
	$(PY) -m flutterlab.symbolic

check-generated: $(STAMP)
	$(PY) -m flutterlab.symbolic --check

clean:
	rm -rf book/_build book/executed
