# make demo: create .venv, install, play CAMBADA vs chase (5v5) and the shipped learned policy (on top of
# CAMBADA, trained against chase) vs CAMBADA (5v5), writing videos and result tables to out/
# make test: create .venv, install, run the test suite
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test bench clean

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	# CPU build of PyTorch first (a plain `torch` may pull a multi-GB CUDA build).
	$(BIN)/pip install --quiet torch==2.13.0
	$(BIN)/pip install --quiet -e ".[train,test]"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/soccer-env demo --out out
	$(BIN)/soccer-env demo --blue shipped:role_5v5_vs_chase --yellow cambada --team-size 5 --duration 30 --out out/learned_vs_cambada

test: $(STAMP)
	$(BIN)/python -m pytest -q

bench: $(STAMP)
	$(BIN)/python -m benchmarks.speed

clean:
	rm -rf $(VENV) out
