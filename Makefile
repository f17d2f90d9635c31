# `make demo` and `make test` work on a fresh clone: both install what they need first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
APT_PACKAGES := gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm cppcheck

.PHONY: install toolchain demo test fuzz bench validate clean report

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test,sim]'
	touch $@

# The embedded checks need Debian's cross toolchain, emulator and MISRA checker.
toolchain:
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

demo: install toolchain
	$(PY) -m aerolang.demo

test: install toolchain $(EDITOR_TOOLS)
	$(PY) -m pytest -q -p no:cacheprovider

# Long campaigns: random programs across the backends and front-end fuzzing, then 10 million
# arguments per portable-math function, C against the Python mirror.
fuzz: install toolchain
	$(PY) -m aerolang.fuzz --long
	AEROLANG_MATH_FUZZ=1 $(PY) -m pytest -q -p no:cacheprovider tests/math/test_math_bits.py

# Pint is a benchmark-only dependency (the runtime-units comparison of the Python backend).
bench: install toolchain
	$(PY) -m pip install -q -e '.[bench]'
	$(PY) -m aerolang.bench

# Cortex-M code size and worst-case stack of every example's generated C
report: install toolchain
	$(PY) -m aerolang.toolchain.report examples/*.aero

# Peer codes for the aerodynamic comparison live outside the runtime dependencies.
VALIDATE_VENV := .venv-validate
$(VALIDATE_VENV)/.installed:
	$(PYTHON) -m venv $(VALIDATE_VENV)
	$(VALIDATE_VENV)/bin/pip install -q aerosandbox==4.2.10 pterasoftware==5.1.0 openaerostruct==2.12.0 openmdao==3.45.1
	touch $@

validate: install $(VALIDATE_VENV)/.installed
	$(PY) validate/run_validation.py

clean:
	rm -rf $(VENV) out build .pytest_cache .hypothesis
