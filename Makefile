# The two commands of the README: `make lab` and `make test`. Each creates .venv when missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# Keep in step with [build-system] requires in pyproject.toml (tests/test_packaging.py checks).
BUILD_DEPS := "meson-python>=0.15" "meson>=1.1" ninja "pythran>=0.16" "numpy>=1.25"
# An editable install with build isolation points its rebuild hook into a deleted temporary
# environment, so the build requirements go into .venv and the install uses them.
INSTALL := $(BIN)/pip install --no-build-isolation -e
# meson and ninja are found on PATH, at install time and by the editable rebuild hook.
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: test lab validate bench fuzz lint clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(VENV)/.build-deps: $(BIN)/python
	$(BIN)/pip install --quiet $(BUILD_DEPS)
	touch $@

$(VENV)/.dev: $(VENV)/.build-deps pyproject.toml
	$(INSTALL) '.[dev]'
	touch $@

$(VENV)/.lab: $(VENV)/.build-deps pyproject.toml
	$(INSTALL) '.[lab]'
	touch $@

test: $(VENV)/.dev
	$(BIN)/python -m pytest $(PYTEST_ARGS)

# JupyterLab refuses to start as root without --allow-root (containers and CI machines run as root).
LAB_FLAGS := $(if $(filter 0,$(shell id -u)),--allow-root)

lab: $(VENV)/.lab
	$(BIN)/jupyter lab $(LAB_FLAGS) notebooks/

validate: $(VENV)/.dev
	$(BIN)/python -m mvt.validation -o validation/report

bench: $(VENV)/.dev
	$(BIN)/python -m pytest benchmarks --benchmark-only --benchmark-columns=median,iqr,rounds \
		--benchmark-sort=name -p no:randomly $(PYTEST_ARGS)

fuzz: $(VENV)/.dev
	MVT_FUZZ_EXAMPLES=200000 $(BIN)/python -m pytest tests -m fuzz $(PYTEST_ARGS)

lint: $(VENV)/.dev
	$(BIN)/ruff check mvt tests validation benchmarks

clean:
	rm -rf build validation/report .pytest_cache .benchmarks

# -- issue 26: sanitizers and fuzzing (docs/security.md) ------------------------------------------
.PHONY: sanitize sanitize-subset fuzz-cov
# every kernel and SIMD build this processor runs, with ASan + UBSan, and the whole test suite
sanitize: $(VENV)/.dev
	PYTHON=$(abspath $(BIN)/python) .ci/sanitize $(PYTEST_ARGS)

# the CI subset (.ci/sanitize-subset): a few kernels and their tests
sanitize-subset: $(VENV)/.dev
	PYTHON=$(abspath $(BIN)/python) .ci/sanitize-subset

# coverage-guided fuzzing (atheris): every harness of fuzz/harnesses.py, the readers for
# FUZZ_SECONDS each and the kernel families for FUZZ_KERNEL_SECONDS, on a clang ASan build of
# the kernels (build/fuzz); new coverage is merged into tests/corpus/NAME. `make fuzz` is the
# hypothesis side (readers and parameters, many examples).
FUZZ_SECONDS ?= 600
FUZZ_KERNEL_SECONDS ?= 180
fuzz-cov: $(VENV)/.dev
	PYTHON=$(abspath $(BIN)/python) FUZZ_SECONDS=$(FUZZ_SECONDS) \
		FUZZ_KERNEL_SECONDS=$(FUZZ_KERNEL_SECONDS) fuzz/campaign.sh
