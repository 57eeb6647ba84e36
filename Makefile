# gielis: the two commands a newcomer runs are `make demo` and `make test`.
# Both set everything up first (idempotent): Debian packages, .venv, the package itself.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export PYOPENGL_PLATFORM ?= osmesa

.PHONY: setup sysdeps sysdeps-test demo test test-slow test-all test-fast lint format bench clean

setup: sysdeps $(STAMP)

# Debian packages: libosmesa6 for offscreen rendering (always), chromium for browser tests,
# prusa-slicer for the slicer's tests (gielis score --slicer).
sysdeps:
	@scripts/ensure-debs.sh libosmesa6

sysdeps-test:
	@scripts/ensure-debs.sh libosmesa6 chromium prusa-slicer

$(STAMP): pyproject.toml setup.py
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	@# opencv-python-headless (before the contrib wheel) and the contrib wheel both provide cv2
	@$(BIN)/python -m pip uninstall --quiet --yes opencv-python-headless 2>/dev/null || true
	$(BIN)/python -m pip install --quiet -e '.[dev,dask]'
	@touch $(STAMP)

demo: setup
	$(BIN)/python -m gielis.cli.demo

# The tests, the docstring examples and every benchmark's --quick among them
# (tests/test_doctests.py, tests/test_benchmarks.py): everything but the tests marked slow,
# which CI runs too (`make test-slow`, .ci/run). Any skip fails.
test: sysdeps-test $(STAMP)
	$(BIN)/python -m pytest -q --timeout=900 --no-skips --durations=15 -m "not slow" tests $(PYTEST_ARGS)

# The long tests (end-to-end runs, round trips over many genomes, the type check).
test-slow: sysdeps-test $(STAMP)
	$(BIN)/python -m pytest -q --timeout=1800 --no-skips --durations=15 -m slow tests $(PYTEST_ARGS)

# Both, as CI runs them.
test-all: test test-slow

# The quick loop while developing (skips allowed).
test-fast: sysdeps-test $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow" tests $(PYTEST_ARGS)

lint: $(STAMP)
	$(BIN)/ruff check .

format: $(STAMP)
	$(BIN)/ruff format .

bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache .hypothesis test-artifacts
