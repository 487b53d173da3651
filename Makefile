# Every target sets itself up: a fresh machine needs only python3, gcc and make.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup demo test lint bench golden clean

setup: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -r requirements.txt
	$(BIN)/python -m pip install -q --no-deps -e .
	touch $(STAMP)

# The demo times a fixed subset, two functions of one robot (not all that `make bench`
# times): Pinocchio's side is compiled from its headers, tens of seconds per function.
DEMO_FUNCTIONS := rnea,crba

demo: $(STAMP)
	$(BIN)/kindsl check examples/hyq/test_hyq.kindsl
	$(BIN)/kindsl info examples/hyq/test_hyq.kindsl
	$(BIN)/kindsl generate examples/hyq/test_hyq.kindsl --target cpp -o out/demo/hyq --quiet
	$(BIN)/kindsl bench ex-hyq --no-native --functions $(DEMO_FUNCTIONS) --out out/demo/bench

test: $(STAMP)
	bash scripts/ensure-octave.sh
	bash scripts/ensure-clang-format.sh
	$(BIN)/python -m pytest

# Rewrite the golden files of the generated code after an intended change.
golden: $(STAMP)
	$(BIN)/python -m pytest tests/test_codegen_output.py -k golden --update

# The full benchmark against Pinocchio (about 47 minutes on 2 cores from an empty build).
bench: $(STAMP)
	$(BIN)/kindsl bench --json bench-out/results.json --plot benchmarks/bench.png \
		--results benchmarks/RESULTS.md
	$(BIN)/python -m kindsl.bench.python_bench --markdown benchmarks/PYTHON.md

lint: $(STAMP)
	$(BIN)/ruff check src tests
	$(BIN)/mypy

clean:
	rm -rf $(VENV) build out bench-out
