# basesense: `make demo` sets everything up and runs the headline experiment; `make test` runs every test.
SHELL := /bin/bash
ENV := . scripts/env.sh &&

.PHONY: setup demo test test-fast bench
setup:
	bash scripts/setup.sh

demo: setup
	$(ENV) basesense experiment $${EXPERIMENT:-puma-fine-triangle} && basesense report -o runs/report.md

# Two workers (this machine has 2 cores), whole files per worker so a module's shared run is made once, in the
# order tests/conftest.py gives them (the longest first; xdist would sort them by their number of tests).
test: setup
	$(ENV) python -m pytest -m "slow or not slow" -n 2 --dist loadfile --no-loadscope-reorder --durations=25 tests

test-fast: setup
	$(ENV) python -m pytest tests

bench: setup
	$(ENV) for b in bench/*.py; do python $$b || exit 1; done
