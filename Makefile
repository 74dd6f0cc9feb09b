# Two commands: `make demo` (set up and run the main job) and `make test`.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test faults lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

# The comparison clears results/demo (--force: a repeated demo starts clean), then the stock script writes beside it.
demo: $(STAMP)
	$(BIN)/glider-compare --policy results/policies/robust-limit.pt --label robust-limit \
		--controllers learned lqr lqr-decoupled lqr-glide lqr-optimal \
		--launch LC1 LC2 --condition calm turbulence --runs 3 --seed 0 --out results/demo --force
	$(BIN)/glider-jsbsim vtail_glider_lc2 --out results/demo > /dev/null
	$(BIN)/python -m glider_rl.cli.script_summary results/demo/vtail_glider_lc2.csv

# One worker per core, at most 4 (each holds JSBSim, torch and a polar); a test file stays on one worker, so its
# module fixtures (the demo's comparison) are built once.
test: $(STAMP)
	$(BIN)/python -m pytest -n auto --maxprocesses 4 --dist loadfile

# Two tests at a time: the comparisons and the sweep (two processes each, and limits in seconds) one after another
# on one worker, the training runs (one thread each) beside them (tests/test_faults.py, BOTH_CORES; on this 2-core
# machine 211 s against 376 s one test at a time).
faults: $(STAMP)
	$(BIN)/python -m pytest -m faults tests/test_faults.py -n 2 --dist loadgroup

lint: $(STAMP)
	$(BIN)/ruff check glider_rl tests benchmarks
	$(BIN)/lint-imports

clean:
	rm -rf $(VENV) results/demo
