# loadcalc: every target creates the virtual environment it needs by itself.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
DECKS  := .venv-decks
DECKS_STAMP := $(DECKS)/.installed

# generated models are cached inside the virtual environment
export LOADCALC_CACHE_DIR ?= $(CURDIR)/$(VENV)/loadcalc-cache

.PHONY: run test bench bench-peer lint clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

# the tests' reader of Nastran decks (pyNastran needs numpy < 2: an environment of its own)
$(DECKS_STAMP): tests/readers/requirements-decks.txt
	$(PYTHON) -m venv $(DECKS)
	$(DECKS)/bin/pip install --quiet --no-deps -r tests/readers/requirements-decks.txt
	touch $(DECKS_STAMP)

## run: the main job on the shipped example (the Powerllel loader's dig cycle in [W] Table 1 soil)
run: $(STAMP)
	$(BIN)/loadcalc validate configs/machines/powerllel_loader.yaml
	$(BIN)/loadcalc run configs/runs/dig_table1.yaml

## test: lint (ruff, and the layers contract by import-linter), the model topologies compiled two at a time (tools/warm_cache.py), the whole
## test suite on two workers, then the CI gate: a small sweep and each shipped load-case
## catalogue compared with their baselines
test: $(STAMP) $(DECKS_STAMP)
	$(BIN)/ruff check loadcalc tests bench tools
	$(BIN)/ruff format --check loadcalc tests bench tools
	$(BIN)/lint-imports --no-cache
	$(BIN)/python tools/warm_cache.py --workers 2
	LOADCALC_BDF_PYTHON=$(CURDIR)/$(DECKS)/bin/python $(BIN)/pytest -q -n 2
	printf '%s\n' configs/machines/*.yaml configs/soils/*.yaml configs/operators/*.yaml \
	    configs/runs/*.yaml configs/sweeps/*.yaml configs/loadcases/*.yaml | \
	    xargs -P 2 -I{} sh -c '$(BIN)/loadcalc validate --strict {} > /dev/null'
	$(BIN)/loadcalc sweep configs/sweeps/ci_small.yaml -o out/ci_small --workers 2
	$(BIN)/loadcalc compare configs/baselines/ci_small out/ci_small --tolerance 5% \
	    --tolerances configs/baselines/tolerances.yaml --junit out/gate.xml --json out/gate.json
	for m in powerllel zbar; do \
	    $(BIN)/loadcalc loadcases configs/loadcases/$${m}_loader.yaml -o out/loadcases_$$m \
	        > /dev/null || exit 1; \
	    $(BIN)/loadcalc compare configs/baselines/loadcases_$$m out/loadcases_$$m --tolerance 5% \
	        --tolerances configs/baselines/tolerances.yaml --junit out/gate_loadcases_$$m.xml \
	        --json out/gate_loadcases_$$m.json || exit 1; done

## bench: speed and memory figures, printed
bench: $(STAMP)
	$(BIN)/python bench/bench_core.py
	$(BIN)/python bench/bench_run.py
	$(BIN)/python bench/bench_dig.py
	$(BIN)/python bench/bench_sweep.py
	$(BIN)/python bench/bench_contacts.py
	$(BIN)/python bench/bench_loadcases.py
	$(BIN)/python bench/bench_flexible.py
	$(BIN)/python bench/bench_water.py
	$(BIN)/python bench/bench_envelope.py

## bench-peer: loadcalc beside the Exudyn peer on the boom cycle and on a flexible arm's swing
## (installs the optional "bench" extra)
bench-peer: $(STAMP)
	$(BIN)/pip install --quiet -e '.[dev,bench]'
	$(BIN)/python bench/bench_peer.py
	$(BIN)/python -W ignore::DeprecationWarning bench/peer_flexible.py

lint: $(STAMP)
	$(BIN)/ruff check loadcalc tests bench tools
	$(BIN)/ruff format --check loadcalc tests bench tools
	$(BIN)/lint-imports --no-cache

clean:
	rm -rf $(VENV) $(DECKS) out .pytest_cache
