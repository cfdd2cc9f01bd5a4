# optri: the entry points.  Everything real lives in CMake; this file only
# installs what a fresh Debian 12 machine lacks, picks the build directories
# and runs the suites in a fixed order.
#
#   make            configure and build into build/
#   make demo       build, then triangulate the Oxford Model House with the CLI (a
#                   table), then with optrid over LCM (points/s, error vs linear, a PLY)
#   make test       build, ctest, pytest (once bindings/python exists), optrid's
#                   fuzz target (make fuzz), then the whole ctest suite again
#                   under ASan+UBSan in build-san/
#   make bench      build and run the benchmarks (optri_bench, optrid_bench, optrid's
#                   10-minute soak (tests/optrid/e2e.py soak), then
#                   gtsam_bench.py: optri against GTSAM, which it installs in the venv)
#   make format     clang-format the C/C++ sources (if clang-format is installed)
#   make clean      remove the build directories
#
# Variables (override on the command line, e.g. `make test JOBS=1`):
#   HOUSE_DIR   the Oxford VGG Model House data (default: tests/data/oxford-house, in the tree)
#   BUILD_DIR   normal build (default: build), SAN_DIR sanitizer build (build-san),
#               FUZZ_DIR the clang + libFuzzer tree of `make fuzz` (build-fuzz)
#   FUZZ_SECONDS how long `make fuzz` fuzzes optrid's handler (default: 60)
#   BUILD_TYPE  CMake build type of both builds (default: RelWithDebInfo)
#   JOBS        parallel compile jobs (default: 2, the machine's core count)
#   PYTHON      interpreter that makes the venv (default: python3)
#   BENCH_ARGS  arguments of optri_bench, e.g. BENCH_ARGS=--quick;
#               OPTRID_BENCH_ARGS those of optrid_bench (e.g. --quick),
#               GTSAM_BENCH_ARGS those of tests/bench/gtsam_bench.py (--points N)
#   SOAK_SECONDS how long optrid's soak runs in `make bench` (default: 600; needs root,
#               as it runs in its own network namespace)
#   NO_DEPS=1   skip the package check (for machines that are not Debian)

HOUSE_DIR  ?= tests/data/oxford-house
BUILD_DIR  ?= build
SAN_DIR    ?= build-san
FUZZ_DIR   ?= build-fuzz
FUZZ_SECONDS ?= 60
BUILD_TYPE ?= RelWithDebInfo
JOBS       ?= 2
PYTHON     ?= python3
CMAKE      ?= cmake
CTEST      ?= ctest
CMAKE_ARGS ?=
BENCH_ARGS ?=
OPTRID_BENCH_ARGS ?=
SOAK_SECONDS ?= 600

VENV := $(BUILD_DIR)/venv
HOUSE_ABS := $(abspath $(HOUSE_DIR))

# Debian 12 packages the build and the tests need.  build-essential, cmake
# and pkg-config are usually there already; the rest usually are not.
# python3-venv and python3-dev are added only when $(PYTHON) lacks venv or
# its C headers (a pyenv interpreter has both; Debian's python3 may not).
# clang and libclang-rt-14-dev: the libFuzzer target of optrid (make fuzz).
# gcc-arm-none-eabi, libnewlib-arm-none-eabi and qemu-system-arm: the core
# cross-built for a Cortex-M4F and run emulated (ctest embedded.cortex_m4).
APT_PACKAGES := build-essential cmake pkg-config libopencv-dev libeigen3-dev check \
                libsubunit-dev liblcm-dev liblcm-bin libglib2.0-dev iproute2 \
                clang libclang-rt-14-dev \
                gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm

# Every test runner must fail the run on its first finding: LeakSanitizer on,
# and abort (not just report) on ASan and UBSan errors.
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
           UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# The optrid end-to-end tests run Python from the test venv (PyPI lcm, the
# optri package, cv2 as the oracle); ctest therefore needs the venv first.
CONFIGURE_ARGS := -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) -DOPTRI_HOUSE_DIR=$(HOUSE_ABS) \
                  -DOPTRI_TEST_PYTHON=$(abspath $(VENV))/bin/python $(CMAKE_ARGS)

# The Python suite joins `make test` only once the package exists, so that
# the target works before and after it lands.
ifneq ($(wildcard bindings/python/pyproject.toml),)
PYTEST_GOAL := pytest
endif

# One step at a time: each build already uses $(JOBS) cores, and the test
# steps must run in the order given.
.NOTPARALLEL:

.PHONY: all deps build build-san demo test ctest pytest fuzz test-san bench format format-check clean

all: build

# ---- packages -----------------------------------------------------------
# dpkg-query first, so that a machine that has everything needs neither the
# network nor root.  Installs as root, or through sudo when not root.
deps:
ifeq ($(NO_DEPS),)
	@if ! command -v dpkg-query >/dev/null 2>&1; then \
	    echo "deps: no dpkg-query, not Debian: install the equivalents of $(APT_PACKAGES) by hand"; \
	    exit 0; \
	fi; \
	missing=""; \
	for p in $(APT_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' "$$p" 2>/dev/null | grep -q '^install ok installed$$' \
	        || missing="$$missing $$p"; \
	done; \
	if ! $(PYTHON) -c 'import venv, ensurepip' >/dev/null 2>&1; then \
	    missing="$$missing python3-venv"; \
	fi; \
	if ! $(PYTHON) -c 'import os, sys, sysconfig; \
	        sys.exit(not os.path.isfile(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' \
	        >/dev/null 2>&1; then \
	    missing="$$missing python3-dev"; \
	fi; \
	if [ -z "$$missing" ]; then \
	    echo "deps: all packages present"; \
	else \
	    echo "deps: installing$$missing"; \
	    if [ "$$(id -u)" = 0 ]; then sudo=; else sudo=sudo; fi; \
	    $$sudo apt-get update -qq && \
	    DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends \
	        $$missing </dev/null; \
	fi
endif

# ---- builds -------------------------------------------------------------
# Re-running the configure step is cheap (a few seconds) and never forces a
# recompile by itself; it keeps the cache in line with the variables above.
build: deps
	$(CMAKE) -S . -B $(BUILD_DIR) $(CONFIGURE_ARGS)
	$(CMAKE) --build $(BUILD_DIR) -j$(JOBS)

build-san: deps
	$(CMAKE) -S . -B $(SAN_DIR) $(CONFIGURE_ARGS) -DOPTRI_SANITIZE=ON
	$(CMAKE) --build $(SAN_DIR) -j$(JOBS)

# ---- programs -----------------------------------------------------------
demo: build
	@test -f service/demo/house_demo.sh || { echo "demo: service/demo/house_demo.sh is missing"; exit 1; }
	@test -d "$(HOUSE_DIR)" || { echo "demo: no house data at $(HOUSE_DIR) (set HOUSE_DIR=...)"; exit 1; }
	sh service/demo/house_demo.sh $(BUILD_DIR)/service/optri $(HOUSE_DIR)
	sh service/demo/daemon_demo.sh $(BUILD_DIR) $(HOUSE_DIR) $(BUILD_DIR)/demo

bench: build $(VENV)/.bench-installed
	@if [ -x $(BUILD_DIR)/tests/bench/optri_bench ]; then \
	    echo "$(BUILD_DIR)/tests/bench/optri_bench $(BENCH_ARGS)"; \
	    OPTRI_HOUSE_DIR=$(HOUSE_ABS) $(BUILD_DIR)/tests/bench/optri_bench $(BENCH_ARGS); \
	else \
	    echo "bench: $(BUILD_DIR)/tests/bench/optri_bench was not built (no tests/bench yet?)"; \
	    exit 1; \
	fi
	sh tests/bench/optrid_bench.sh $(BUILD_DIR) $(OPTRID_BENCH_ARGS)
	$(VENV)/bin/python tests/optrid/e2e.py soak --seconds $(SOAK_SECONDS) \
	    --optrid $(BUILD_DIR)/service/optrid --types $(BUILD_DIR)/lcmtypes/python \
	    --work $(BUILD_DIR)/tests/optrid/work/soak
	$(VENV)/bin/python tests/bench/gtsam_bench.py $(GTSAM_BENCH_ARGS)

# GTSAM for the N-view comparison, in the test venv, only for `make bench`.
$(VENV)/.bench-installed: $(VENV)/.installed tests/bench/requirements.txt
	$(VENV)/bin/python -m pip install --progress-bar off -r tests/bench/requirements.txt
	touch $@

# ---- tests --------------------------------------------------------------
# Order: the plain suite first (fastest feedback), then Python, then the same
# suite under the sanitizers.  Make stops at the first failing step.
test: ctest $(PYTEST_GOAL) fuzz test-san

# --no-tests=error: an empty suite is a failure, not a pass.
ctest: build $(VENV)/.installed
	cd $(BUILD_DIR) && $(CTEST) --output-on-failure --no-tests=error -j$(JOBS)

# optrid's libFuzzer target, once per `make test` (not in both builds): a
# clang tree of its own, only the fuzz target built, FUZZ_SECONDS of fuzzing.
fuzz: deps
	$(CMAKE) -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
	    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
	    -DOPTRI_SANITIZE=ON -DOPTRI_FUZZ=ON -DOPTRI_FUZZ_SECONDS=$(FUZZ_SECONDS) \
	    -DOPTRI_HOUSE_DIR=$(HOUSE_ABS) $(CMAKE_ARGS)
	$(CMAKE) --build $(FUZZ_DIR) -j$(JOBS) --target optrid_fuzz optrid_fuzz_seeds
	cd $(FUZZ_DIR) && $(SAN_ENV) $(CTEST) --output-on-failure --no-tests=error -L fuzz

test-san: build-san $(VENV)/.installed
	cd $(SAN_DIR) && $(SAN_ENV) $(CTEST) --output-on-failure --no-tests=error -j$(JOBS)

# The venv is (re)filled only when the package's inputs change: pip rebuilds
# the extension from scratch each time, and that needs the network.
PY_INPUTS := $(shell find bindings/python lib CMakeLists.txt tests/optrid/requirements.txt -type f \
                 -not -path '*/build/*' -not -path '*.egg-info*' -not -path '*__pycache__*' \
                 -not -name '*.so' 2>/dev/null)

$(VENV)/.installed: $(PY_INPUTS)
	@test -f bindings/python/pyproject.toml || { echo "pytest: bindings/python/pyproject.toml is missing"; exit 1; }
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --progress-bar off \
	    $(if $(wildcard bindings/python/requirements-test.txt),-r bindings/python/requirements-test.txt,pytest) \
	    $(if $(wildcard tests/optrid/requirements.txt),-r tests/optrid/requirements.txt) \
	    ./bindings/python
	touch $@

pytest: deps $(VENV)/.installed
	@test -d tests/python || { echo "pytest: tests/python is missing"; exit 1; }
	OPTRI_HOUSE_DIR=$(HOUSE_ABS) $(VENV)/bin/python -m pytest -q tests/python

# ---- housekeeping -------------------------------------------------------
FORMAT_FILES = $(shell find lib service bindings tests -type f \
                   \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' -o -name '*.cc' \) \
                   -not -path '*/build/*' 2>/dev/null)

format:
	@if command -v clang-format >/dev/null 2>&1; then \
	    clang-format -i $(FORMAT_FILES) && echo "format: $(words $(FORMAT_FILES)) files"; \
	else \
	    echo "format: clang-format is not installed (apt-get install clang-format); nothing done"; \
	fi

# Fails when a file is not formatted; changes nothing.
format-check:
	@command -v clang-format >/dev/null 2>&1 || { echo "format-check: clang-format is not installed"; exit 1; }
	clang-format --dry-run -Werror $(FORMAT_FILES)

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR) $(FUZZ_DIR)
