# Quick start: `make run` (the main job) and `make test` (lint + the whole suite).
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
RUN_DIR ?= runs/main

.PHONY: run test lint bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/blocks run graphs/reflex.yaml --duration 60 --out $(RUN_DIR) --force --video

test: $(STAMP)
	$(BIN)/ruff check .
	MUJOCO_GL=egl $(BIN)/python -m pytest

bench: $(STAMP)
	$(BIN)/blocks bench
	$(BIN)/blocks bench --plant
	$(BIN)/blocks bench graphs/reflex.yaml

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache
