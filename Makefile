# bvkit: the two commands are `make demo` and `make test`; both start with `make setup`.
SHELL := /bin/bash
.DEFAULT_GOAL := demo

VENV      := .venv
PY        := $(VENV)/bin/python
BUILD     := build/cpp
JOBS      ?= $(shell nproc)
export BVKIT_MESHES ?= $(abspath ../shared/meshes)
# build/cpp and the Python wheel's build compile the library with the same
# flags: ccache (CMake reads the launcher from the environment when it first
# configures a build dir) compiles it once, which saves CI minutes. One
# compiler name for both, so that the cache keys agree.
export CMAKE_CXX_COMPILER_LAUNCHER ?= ccache
export CXX ?= g++

APT_PACKAGES := build-essential cmake ninja-build pkg-config libhwy-dev libtbb-dev \
                libgtest-dev libbenchmark-dev libgmp-dev python3-dev python3-venv \
                clang libclang-rt-14-dev ccache
PIP_BUILD    := pip scikit-build-core nanobind numpy build auditwheel patchelf
# hypothesis pinned: the property tests are derandomized (strategies.py), and
# only a fixed version generates the same examples in every run and on CI.
PIP_RUNTIME  := ruff==0.17.8 clang-format==23.1.3 trimesh pytest pytest-xdist hypothesis==6.170.40 matplotlib tqdm scipy dask distributed zarr

.PHONY: setup apt venv install lint format stubs build test test-cpp test-python demo clean test-asan test-tsan test-fuzz \
        wheel wheel-all sdist test-wheel test-wheel-all peers bvh-peers

# A step's start time in the log (CI time is budgeted: this is where it goes).
STAMP = @echo "== $@ $$(date +%T)"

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
	$(STAMP)
	$(PY) -m pip install -q --no-build-isolation --no-deps .

## lint: ruff (pyproject.toml's rules) and its formatter, and clang-format
## (.clang-format) over the tracked C++ files, checking only; `make format` rewrites.
LINT_PATHS := python tests/python tests/fuzz bench scripts
CXX_SOURCES = $(shell git ls-files '*.cc' '*.h' 2>/dev/null)
lint: venv
	$(STAMP)
	$(VENV)/bin/ruff check $(LINT_PATHS)
	$(VENV)/bin/ruff format --check $(LINT_PATHS)
	@echo "clang-format --dry-run -Werror over $(words $(CXX_SOURCES)) C++ files"
	@$(VENV)/bin/clang-format --dry-run -Werror $(CXX_SOURCES)

format: venv
	$(VENV)/bin/ruff format $(LINT_PATHS)
	$(VENV)/bin/clang-format -i $(CXX_SOURCES)

## stubs: regenerate python/bvkit/_core.pyi from the installed extension (test_stubs.py checks it).
stubs: install
	$(PY) -m nanobind.stubgen -q -m bvkit._core -o python/bvkit/_core.pyi

## build: the C++ library, tests and benchmarks.
build: apt
	$(STAMP)
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

test-cpp: build
	$(STAMP)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Two workers (pytest-xdist): most tests are single-threaded numpy and
# hypothesis work, so this halves a step that took two minutes of CI.
test-python: setup
	$(STAMP)
	cd tests/python && ../../$(PY) -m pytest -q -n $(JOBS)

## test: everything, C++ then Python, the wheel as a user installs it, then the sanitizer and fuzzing runs.
test: setup lint test-cpp test-python test-wheel test-asan test-tsan test-fuzz
	$(STAMP) done

# Sanitizer builds (cmake/Sanitizers.cmake), each in its own dir, GCC, -O1, only
# the test binaries they run: build/asan (ASan + UBSan), build/tsan (TSan; oneTBB
# is not instrumented, tests/sanitizers/tsan.supp says what that leaves checked).
# -g1: line tables (sanitizer reports keep file:line) without full debug info.
SAN_CMAKE  := -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
              -DBVKIT_BUILD_BENCH=OFF
# parallel_test and targets_test (86 s together under ASan) are left out of ASan
# for CI time: parallel_test runs in the plain and TSan builds, targets_test in
# the plain build only.
ASAN_TESTS := aabb_test kdop_test sphere_test min_sphere_solver_test validation_test normal_sets_test \
              batch_test hostile_test degenerate_test obb_test passes_test finish_test \
              partial_test obb_minimal_test tri_tri_test bvh_build_test collide_test
TSAN_TESTS := parallel_test batch_test bvh_build_test collide_test
# A binary's tests under a sanitizer can be narrowed to a gtest filter, for CI
# time: the BVH tests' seven shared meshes and every-target byte comparison
# (1m44 under ASan) run in the plain build; TSan gets the tests that run the
# BVH build, fit and refit and the collision traversal on several threads.
SAN_FILTER_asan_bvh_build_test := -Shared/*:BvhBuild.SameBytesForEveryThreadCountAndTarget
SAN_FILTER_tsan_bvh_build_test := BvhBuild.SameBytesWithParallelBinning:BvhBuild.SphereAndObbTreesContainTheirVertices:BvhRefit.*
SAN_FILTER_tsan_collide_test   := Collide.ThreadCounts*
san_filter = --gtest_filter='$(if $(SAN_FILTER_$(1)_$(2)),$(SAN_FILTER_$(1)_$(2)),*)'
FUZZ_SECONDS ?= 45

test-asan: apt
	$(STAMP)
	cmake -S . -B build/asan $(SAN_CMAKE) -DBVKIT_SANITIZE=address,undefined >/dev/null
	cmake --build build/asan -j $(JOBS) --target $(ASAN_TESTS)
	@# JOBS binaries at a time (each mostly single-threaded), each into its own
	@# log; a failing binary's log is printed and fails the step.
	@mkdir -p build/asan/logs; printf '%s\n' $(foreach t,$(ASAN_TESTS),"$(t) $(call san_filter,asan,$(t))") | \
	  xargs -d '\n' -P $(JOBS) -I{} sh -c 'set -- {}; \
	  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	      build/asan/tests/cpp/$$1 --gtest_brief=1 "$$2" >build/asan/logs/$$1.log 2>&1; then echo "asan: $$1 passed"; \
	   else echo "asan: $$1 FAILED"; cat build/asan/logs/$$1.log; exit 255; fi'

test-tsan: apt
	$(STAMP)
	cmake -S . -B build/tsan $(SAN_CMAKE) -DBVKIT_SANITIZE=thread >/dev/null
	cmake --build build/tsan -j $(JOBS) --target $(TSAN_TESTS)
	@$(foreach t,$(TSAN_TESTS),echo "tsan: $(t)" && \
	  TSAN_OPTIONS="halt_on_error=1 history_size=7 report_atomic_races=0 suppressions=$(abspath tests/sanitizers/tsan.supp)" \
	  build/tsan/tests/cpp/$(t) --gtest_brief=1 $(call san_filter,tsan,$(t)) &&) true

# The libFuzzer target: clang, -fsanitize=fuzzer,address,undefined on the target
# and the exact checkers, linked against build/cpp's library (tests/fuzz/README.md
# says why the library itself is not re-instrumented here).
FUZZ_BIN := build/fuzz/fuzz_bvkit
$(FUZZ_BIN): tests/fuzz/fuzz_bvkit.cc build
	@mkdir -p build/fuzz
	clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	  -Iinclude -Isrc -Itests/cpp $< $(BUILD)/tests/cpp/libbvkit_testing.a $(BUILD)/libbvkit_ply.a $(BUILD)/libbvkit.a \
	  -lhwy -ltbb -lgmp -lgtest -lpthread -o $@

# The partials' byte readers: their three sources are compiled into the target
# with the fuzzer's instrumentation (the linker then takes them before the
# archive's copies), so that coverage steers into FromBytes' validation.
FUZZ_PARTIALS_BIN := build/fuzz/fuzz_partials
PARTIAL_SOURCES   := src/core/partial_bytes.cc src/core/partial_kdop.cc src/core/partial_sphere.cc
FUZZ_PARTIALS_SECONDS ?= 20
$(FUZZ_PARTIALS_BIN): tests/fuzz/fuzz_partials.cc $(PARTIAL_SOURCES) build
	@mkdir -p build/fuzz
	clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -ffp-contract=off \
	  -Iinclude -Isrc $< $(PARTIAL_SOURCES) $(BUILD)/libbvkit.a -lhwy -ltbb -lpthread -o $@

# The hierarchy's file reader, the same way: its source compiled into the target.
FUZZ_BVH_BIN := build/fuzz/fuzz_bvh
BVH_READER_SOURCES := src/bvh/bvh_bytes.cc
FUZZ_BVH_SECONDS ?= 20
$(FUZZ_BVH_BIN): tests/fuzz/fuzz_bvh.cc $(BVH_READER_SOURCES) build
	@mkdir -p build/fuzz
	clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -ffp-contract=off \
	  -Iinclude -Isrc $< $(BVH_READER_SOURCES) $(BUILD)/libbvkit.a -lhwy -ltbb -lpthread -o $@

## test-fuzz: libFuzzer for FUZZ_SECONDS over tests/fuzz/corpus (new inputs go to build/fuzz/corpus),
## then FUZZ_PARTIALS_SECONDS over the partials' readers (tests/fuzz/corpus_partials) and
## FUZZ_BVH_SECONDS over the hierarchy's file reader (tests/fuzz/corpus_bvh).
test-fuzz: $(FUZZ_BIN) $(FUZZ_PARTIALS_BIN) $(FUZZ_BVH_BIN)
	$(STAMP)
	@mkdir -p build/fuzz/corpus build/fuzz/corpus_partials build/fuzz/corpus_bvh
	$(FUZZ_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=60 -rss_limit_mb=4096 \
	  -print_final_stats=1 -artifact_prefix=build/fuzz/ build/fuzz/corpus tests/fuzz/corpus
	$(FUZZ_PARTIALS_BIN) -max_total_time=$(FUZZ_PARTIALS_SECONDS) -max_len=8192 -timeout=20 -rss_limit_mb=2048 \
	  -print_final_stats=1 -artifact_prefix=build/fuzz/partials- build/fuzz/corpus_partials tests/fuzz/corpus_partials
	$(FUZZ_BVH_BIN) -max_total_time=$(FUZZ_BVH_SECONDS) -max_len=8192 -timeout=20 -rss_limit_mb=2048 \
	  -print_final_stats=1 -artifact_prefix=build/fuzz/bvh- build/fuzz/corpus_bvh tests/fuzz/corpus_bvh

# Wheels (scripts/build_wheel.sh): built without build isolation in
# build/{wheel_tag} (the tree `make install` uses for the same Python, so CI's
# wheel is a relink), repaired by auditwheel into dist/ with libtbb and libhwy
# inside. One cp312-abi3 wheel serves CPython 3.12 and later.
WHEEL_PYTHONS := $(firstword $(wildcard $(HOME)/.pyenv/versions/3.10.*/bin/python)) \
                 $(firstword $(wildcard $(HOME)/.pyenv/versions/3.11.*/bin/python)) \
                 $(firstword $(wildcard $(HOME)/.pyenv/versions/3.12.*/bin/python))
# The abi3 wheel is also tested on 3.13 (test-wheel-all).
WHEEL_TEST_PYTHONS := $(WHEEL_PYTHONS) $(firstword $(wildcard $(HOME)/.pyenv/versions/3.13.*/bin/python))
PY_TAG = $(shell $(1) -c 'import sys; v = sys.version_info; print("cp312-abi3" if v >= (3, 12) else "cp%d%d-cp%d%d" % (v[0], v[1], v[0], v[1]))')

## wheel: the binary wheel for the venv's Python, into dist/ (auditwheel-repaired, manylinux).
wheel: venv
	$(STAMP)
	scripts/build_wheel.sh $(PY)

## wheel-all: the wheels for CPython 3.10, 3.11 and 3.12+ (abi3), from ~/.pyenv's interpreters.
wheel-all: venv
	$(STAMP)
	@for py in $(WHEEL_PYTHONS); do scripts/build_wheel.sh $$py || exit 1; done
	@ls -l dist/*.whl

## sdist: the source distribution (builds against the system's oneTBB/Highway; README.md).
sdist: venv
	$(STAMP)
	$(PY) -m pip install -q build
	$(PY) -m build --sdist --no-isolation --outdir dist .

## test-wheel: the venv Python's wheel in a fresh venv, with the system libtbb/libhwy hidden.
test-wheel: wheel
	$(STAMP)
	scripts/test_wheel.sh $$(ls -t dist/bvkit-*-$(call PY_TAG,$(PY))-*manylinux*.whl | head -1) $(PY)

## test-wheel-all: every wheel of wheel-all on its Pythons (3.13 loads the abi3 wheel).
test-wheel-all: wheel-all
	@for py in $(WHEEL_TEST_PYTHONS); do \
	  tag=$$($$py -c 'import sys; v = sys.version_info; print("cp312-abi3" if v >= (3, 12) else "cp%d%d-cp%d%d" % (v[0], v[1], v[0], v[1]))'); \
	  scripts/test_wheel.sh $$(ls -t dist/bvkit-*-$$tag-*manylinux*.whl | head -1) $$py || exit 1; done

# Optional peers for `bvkit bench --peers` and the Open3D interop tests (not in
# make setup: Open3D is about 900 MB installed; without it those tests skip),
# and CGAL with Eigen (header-only) for bench/obb_cgal.cc, which CMake builds
# only where it finds them. The BVH peers (docs/bvh.md, bench/bvh_tables.py,
# bench/bvh_peer_builds.cc) are benchmark-only: Embree 3 and FCL 0.7 from Debian
# for the C++ comparison, python-fcl and Coal (whose wheel also carries its C++
# headers and library) from PyPI; trueform 0.10.7 (PyPI) for `bench --collide` and `--bvh`.
# trueform's licence is non-commercial: it is installed for benchmarking only,
# imported only by the benchmark code (cli/_bench_collide.py, cli/_bvh_trueform.py), and
# nothing of it is copied into bvkit; it is no dependency or extra of the package.
# A peer that does not install is reported and skipped, never fatal.
PEER_APT_PACKAGES := libusb-1.0-0 libcgal-dev libeigen3-dev
PEER_PIP          := open3d
BVH_PEER_APT      := libembree-dev libfcl-dev
BVH_PEER_PIP      := python-fcl coal trueform==0.10.7

## peers: Open3D (and the system library it loads) into the venv; CGAL and Eigen for
## bench/obb_cgal; then the BVH peers (bvh-peers).
peers: venv bvh-peers
	@missing=$$(for p in $(PEER_APT_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi
	$(PY) -m pip install -q $(PEER_PIP)

## bvh-peers: Embree and FCL (Debian) and python-fcl, Coal and trueform (PyPI) for the BVH and
## collision benchmarks; each optional.
bvh-peers: venv
	@missing=$$(for p in $(BVH_PEER_APT); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  for p in $$missing; do \
	    if apt-cache show $$p >/dev/null 2>&1 || { apt-get update -qq && apt-cache show $$p >/dev/null 2>&1; }; then \
	      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$p || echo "bvh-peers: $$p did not install (its benchmark skips)"; \
	    else echo "bvh-peers: no Debian package $$p here (its benchmark skips)"; fi; \
	  done; \
	fi
	@for p in $(BVH_PEER_PIP); do $(PY) -m pip install -q $$p || echo "bvh-peers: pip $$p did not install (its benchmark skips)"; done

## demo: the paper's benchmark tables (bvkit bench) on the meshes (or the built-in shapes),
## then its Figure 4 (bvkit render) for every mesh and for the largest one, into out/.
demo: setup
	$(VENV)/bin/bvkit bench
	@mkdir -p out
	$(VENV)/bin/bvkit render -o out/figure4.png
	$(VENV)/bin/bvkit render --largest --panel 600 --faces 20000 -o out/figure4-largest.png
	@echo "pictures: $(abspath out/figure4.png) $(abspath out/figure4-largest.png)"

clean:
	rm -rf build $(VENV) out dist
