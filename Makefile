# bvkit: the two commands are `make demo` and `make test`; both start with `make setup`.
SHELL := /bin/bash
.DEFAULT_GOAL := demo

VENV      := .venv
PY        := $(VENV)/bin/python
BUILD     := build/cpp
JOBS      ?= $(shell nproc)
export BVKIT_MESHES ?= $(abspath ../shared/meshes)

APT_PACKAGES := build-essential cmake ninja-build pkg-config libhwy-dev libtbb-dev \
                libgtest-dev libbenchmark-dev libgmp-dev python3-dev python3-venv
PIP_BUILD    := pip scikit-build-core nanobind numpy
PIP_RUNTIME  := trimesh pytest hypothesis matplotlib

.PHONY: setup apt venv install build test test-cpp test-python demo clean

## setup: system packages, the virtual environment, and bvkit installed into it (idempotent).
setup: apt venv install

apt:
	@missing=$$(for p in $(APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "apt: installing $$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(VENV)/.deps-stamp: Makefile
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade $(PIP_BUILD) $(PIP_RUNTIME)
	@touch $@

venv: $(VENV)/.deps-stamp

## install: build the extension with scikit-build-core (incremental build dir) into the venv.
install: venv
	$(PY) -m pip install -q --no-build-isolation --no-deps .

## build: the C++ library, tests and benchmarks.
build: apt
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

test-cpp: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-python: setup
	cd tests/python && ../../$(PY) -m pytest -q

## test: everything, C++ then Python.
test: setup test-cpp test-python

## demo: every volume for every mesh (or the built-in shapes), as a table.
demo: setup
	$(PY) -m bvkit demo

clean:
	rm -rf build $(VENV) out
