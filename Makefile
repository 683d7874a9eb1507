# mayaio — the two commands that matter: `make demo` and `make test`.
SHELL := /bin/bash
PYTHON ?= python3
VENV ?= .venv
VPY := $(VENV)/bin/python
export MAYAIO_SHARED ?= $(abspath ../shared)
FUZZ_SECONDS ?= 30
FUZZ_TARGETS = $(notdir $(basename $(wildcard crates/mayaio/fuzz/fuzz_targets/*.rs)))

.PHONY: demo test lint rust-test py-test develop install wheel bench bench-ab fuzz examples clean

$(VENV)/.dev-ready: requirements-dev.txt
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q -r requirements-dev.txt
	touch $@

## demo: set up .venv, install mayaio (release build), run it on examples/ (ends with
## `mayaio view --static demo-out/view ...`: the viewer as files, so the demo never blocks).
demo:
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q .
	PATH="$(abspath $(VENV))/bin:$$PATH" bash examples/demo.sh

## test: formatting, lints, Rust tests, Python and CLI tests (what CI runs).
test: lint rust-test py-test

# lint needs the built extension: mypy.stubtest compares _native.pyi with it.
lint: develop
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	RUSTDOCFLAGS=-Dwarnings cargo doc --workspace --no-deps --quiet
	$(VENV)/bin/ruff check python tests benches examples tools
	$(VENV)/bin/ruff format --check python tests benches examples tools
	$(VENV)/bin/mypy python/mayaio tests/test_py_inputs.py tests/test_py_job_inputs.py
	$(VENV)/bin/python -m mypy.stubtest mayaio --allowlist python/stubtest-allowlist.txt

rust-test:
	cargo test

# The extension is built with the dev profile so that it reuses what `cargo test` built;
# the native `mayaio` binary (what a wheel installs) goes next to the venv's python.
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
develop: $(VENV)/.dev-ready
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --quiet --profile dev
	cargo build --quiet -p mayaio-cli --bin mayaio
	install -m 755 $(TARGET_DIR)/debug/mayaio $(VENV)/bin/mayaio

py-test: develop
	PATH="$(abspath $(VENV))/bin:$$PATH" $(VENV)/bin/pytest -q tests

## install: an optimised build into .venv (what demo uses).
install:
	$(VPY) -m pip install -q .

## wheel: manylinux2014 wheels (glibc >= 2.17) in dist/, linked with zig from PyPI.
wheel: $(VENV)/.dev-ready
	$(VPY) -m pip install -q "ziglang>=0.11"
	PATH="$(abspath $(VENV))/bin:$$PATH" MATURIN_PEP517_ARGS="--zig --compatibility manylinux2014" \
	  $(VPY) -m pip wheel -q --no-deps --no-build-isolation -w dist .

## bench: criterion benchmarks and the Python peer comparisons (see BENCHMARKS.md).
bench: $(VENV)/.dev-ready
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --quiet --release
	cargo bench -p mayaio-benches
	for b in benches/python/*.py; do [ -e "$$b" ] || continue; $(VPY) "$$b" || exit 1; done

## bench-ab: every benchmark for BASE (a git revision) against this tree, interleaved (issue 10;
## BENCHMARKS.md). AB_ARGS=--quick for the short run.
bench-ab:
	$(PYTHON) benches/python/ab_compare.py --build $(BASE) $(AB_ARGS)

## fuzz: a short run of every cargo-fuzz target (FUZZ_SECONDS each, default 30).
fuzz:
	command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
	cd crates/mayaio/fuzz && for t in $(FUZZ_TARGETS); do \
	  cargo +nightly fuzz run $$t -- -max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 || exit 1; \
	done

## examples: regenerate the files in examples/ (they are committed).
examples: develop
	$(VPY) examples/generate.py

clean:
	cargo clean
	rm -rf $(VENV) demo-out
