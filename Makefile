# make demo: create .venv, install, play CAMBADA vs chase (5v5) and the shipped learned policy (on top of
# CAMBADA, trained against chase) vs CAMBADA (5v5), writing videos and result tables to out/
# make test: create .venv, install, run the test suite
# make test-integrations: create .venv-integrations (separate, so `make test` stays fast), install the
# third-party RL clients (the `integrations` extra) and run tests/integrations against them
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
IVENV := .venv-integrations
IBIN := $(IVENV)/bin
ISTAMP := $(IVENV)/.installed

.PHONY: demo test test-integrations bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	# CPU build of PyTorch first (a plain `torch` may pull a multi-GB CUDA build).
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e ".[train,test]"
	touch $(STAMP)

$(ISTAMP): pyproject.toml
	$(PY) -m venv $(IVENV)
	$(IBIN)/pip install --quiet --upgrade pip
	$(IBIN)/pip install --quiet torch==2.13.0
	$(IBIN)/pip install --quiet -e ".[train,test,integrations]"
	touch $(ISTAMP)

demo: $(STAMP)
	$(BIN)/soccer-env demo --out out
	$(BIN)/soccer-env demo --blue shipped:role_5v5_vs_chase --yellow cambada --team-size 5 --duration 30 --out out/learned_vs_cambada

test: $(STAMP)
	$(BIN)/python -m pytest -q

test-integrations: $(ISTAMP)
	$(IBIN)/python -m pytest -q -m integrations tests/integrations

bench: $(STAMP)
	$(BIN)/python -m benchmarks.speed

clean:
	rm -rf $(VENV) $(IVENV) out
