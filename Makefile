# `make demo` and `make test` work on a fresh clone: both install what they need first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
APT_PACKAGES := gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm cppcheck

.PHONY: help install toolchain lint quick golden demo test fuzz bench validate clean report

help: ## this list
	@awk -F':.*## ' '/^[a-z][a-z-]*:.*## / { printf "  make %-10s %s\n", $$1, $$2 }' $(MAKEFILE_LIST)

install: $(STAMP) ## the virtual environment .venv with the test and sim extras

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test,sim]'
	touch $@

# The embedded checks need Debian's cross toolchain, emulator and MISRA checker.
toolchain: ## the Debian cross toolchain, QEMU and cppcheck (needs root; skipped when present)
	@if ! command -v arm-none-eabi-gcc >/dev/null || ! command -v qemu-system-arm >/dev/null \
	    || ! command -v cppcheck >/dev/null || [ ! -d /usr/lib/arm-none-eabi/newlib ]; then \
	  echo "installing $(APT_PACKAGES)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
	    --no-install-recommends $(APT_PACKAGES) >/dev/null; \
	fi

# The TextMate grammar's tests tokenise with VS Code's own tokeniser (npm: vscode-textmate).
EDITOR_TOOLS := editors/textmate/node_modules/.installed
$(EDITOR_TOOLS): editors/textmate/package-lock.json
	@if command -v npm >/dev/null; then \
	  npm ci --prefix editors/textmate --no-audit --no-fund --silent && touch $@; \
	else echo "npm not found: the TextMate grammar tests will be skipped"; fi

demo: install toolchain ## the case study end to end
	$(PY) -m aerolang.demo

test: install toolchain $(EDITOR_TOOLS) lint ## the gates, then the whole test suite
	$(PY) -m pytest -q -p no:cacheprovider

# mypy and import-linter find packages by directory: they read aerolang.* through a symlink tree
# built from pyproject's package-dir (lint-imports from inside it, so ./aerolang is not found first).
SHADOW := build/typecheck
lint: install ## ruff (lint and format), mypy on frontend/ ir/ backends/, the import-linter contracts
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(PY) .ci/shadow_tree.py $(SHADOW) >/dev/null
	$(VENV)/bin/mypy
	cd $(SHADOW) && $(CURDIR)/$(VENV)/bin/lint-imports --config $(CURDIR)/pyproject.toml

# No root, no cross tools: the gates, the front end, the IR and the Python backend.
quick: install lint ## the gates and the front-end, IR and Python-backend tests (no root needed)
	$(PY) -m pytest -q -p no:cacheprovider tests/core tests/backends/python

GOLDEN_TESTS = $(shell grep -rlw --include='test_*.py' golden tests)
golden: install ## rewrite every golden file from the current output (review the diff)
	$(PY) -m pytest -q -p no:cacheprovider --update-golden $(GOLDEN_TESTS)

# Long campaigns: random programs across the backends and front-end fuzzing, then 10 million
# arguments per portable-math function, C against the Python mirror.
fuzz: install toolchain ## long campaigns: random programs, front-end fuzzing, 10^7 math arguments
	$(PY) -m aerolang.fuzz --long
	AEROLANG_MATH_FUZZ=1 $(PY) -m pytest -q -p no:cacheprovider tests/math/test_math_bits.py

# Pint is a benchmark-only dependency (the runtime-units comparison of the Python backend).
bench: install toolchain ## speed figures and goals, written to docs/bench-*.md
	$(PY) -m pip install -q -e '.[bench]'
	@command -v frama-c >/dev/null || (apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	  apt-get install -y -qq --no-install-recommends frama-c-base >/dev/null) # bench_verify's peer
	$(PY) -m aerolang.bench

# Cortex-M code size and worst-case stack of every example's generated C
report: install toolchain ## Cortex-M code size and worst-case stack of the examples
	$(PY) -m aerolang.toolchain.report examples/*.aero

# Peer codes for the aerodynamic comparison live outside the runtime dependencies.
VALIDATE_VENV := .venv-validate
$(VALIDATE_VENV)/.installed:
	$(PYTHON) -m venv $(VALIDATE_VENV)
	$(VALIDATE_VENV)/bin/pip install -q aerosandbox==4.2.10 pterasoftware==5.1.0 openaerostruct==2.12.0 openmdao==3.45.1
	touch $@

validate: install $(VALIDATE_VENV)/.installed ## the simulator against peer aerodynamic codes
	$(PY) validate/run_validation.py

clean: ## remove the environment and build outputs
	rm -rf $(VENV) out build .pytest_cache .hypothesis .mypy_cache
