# The commands the README names. Everything Python lives in .venv (created on demand).
# `make test` is what CI runs (.ci/run).

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.hearth-setup-v7
# Release build of the extension by default (benchmarks and the slow tests need it);
# `make build PROFILE=` gives a quicker debug build while developing.
PROFILE ?= --release
DEMO_OUT ?= out/demo

.PHONY: setup build browser test test-rust test-py lint fmt demo bench docs clean-venv

setup: $(STAMP)

$(STAMP):
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet "maturin==1.16.*" numpy pytest ruff
	$(BIN)/python -m pip install --quiet "gymnasium==1.4.*" "pettingzoo==1.27.*" \
		"stable-baselines3==2.9.*" "sb3-contrib==2.9.*" "torch==2.15.*" matplotlib \
		"onnx==1.23.*" "onnxruntime==1.31.*"
	# Plain ray with RLlib's dependencies one by one (ray[rllib] pins an older Gymnasium).
	$(BIN)/python -m pip install --quiet "ray==2.61.*" pandas pyarrow scipy dm_tree lz4 \
		ormsgpack tensorboardX pydantic pyyaml requests fsspec
	$(BIN)/python -m pip install --quiet "imageio==2.38.*" "imageio-ffmpeg==0.8.*" pillow
	$(BIN)/python -m pip install --quiet "mkdocs==1.6.*" "mkdocs-material==9.8.*" \
		"mkdocstrings==1.0.*" "mkdocstrings-python==2.0.*"
	touch $(STAMP)

build: setup
	VIRTUAL_ENV=$(abspath $(VENV)) PATH="$(abspath $(BIN)):$$PATH" \
		$(BIN)/maturin develop --quiet $(PROFILE)

# Debian's Chromium, for the test that looks at the report page as a person would.
browser:
	command -v chromium >/dev/null 2>&1 || { \
		SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
		$$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
		$$SUDO apt-get install -y -qq --no-install-recommends chromium >/dev/null; }

test-rust:
	cargo test --workspace --exclude hearth-py

test-py: build browser
	HEARTH_BROWSER_TESTS=required $(BIN)/python -m pytest -q tests

test: setup build lint test-rust test-py

lint: setup
	cargo fmt --all --check
	cargo clippy --workspace --all-targets -- -D warnings
	$(BIN)/ruff check python tests examples
	$(BIN)/ruff format --check python tests examples

fmt: setup
	cargo fmt --all
	$(BIN)/ruff format python tests examples
	$(BIN)/ruff check --fix python tests examples

demo: build
	$(BIN)/python -m hearth demo --out $(DEMO_OUT)

bench: build
	$(BIN)/python -m pip install --quiet "minigrid==3.2.*"
	cargo bench -p hearth-env
	$(BIN)/python -m hearth bench

# The documentation site, into site/ (warnings are errors; `$(BIN)/mkdocs serve` previews it).
docs: build
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir site

clean-venv:
	rm -rf $(VENV)
