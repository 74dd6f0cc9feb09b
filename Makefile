# Two commands: `make demo` (set up and run the main job) and `make test`.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p results/demo
	$(BIN)/glider-trim --launch LC1
	$(BIN)/glider-trim --launch LC2
	$(BIN)/glider-trim --launch LC2 --json > results/demo/trim_lc2.json
	$(BIN)/jsbsim --root . scripts/vtail_glider_lc2.xml --outputpath results/demo > results/demo/jsbsim_lc2.log
	$(BIN)/python -m glider_rl.script_summary results/demo/vtail_glider_lc2.csv

test: $(STAMP)
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check glider_rl tests benchmarks

clean:
	rm -rf $(VENV) results/demo
