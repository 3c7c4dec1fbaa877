# Thin wrapper over CMake. `make study` and `make test` are the two commands of README.md.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
# New build directories use Ninja (scripts/install-deps.sh installs ninja-build): it schedules
# objects, not whole targets, so the test files compile beside the library, and it spends far
# less time in the build tool than the Makefile generator (BENCHMARKS.md, "CI time"). CMake reads
# CMAKE_GENERATOR only when it creates a build directory; an existing one keeps its generator.
export CMAKE_GENERATOR ?= Ninja

.PHONY: all deps build study test test-fast sanitize fuzz bench web format format-check clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

## The paper's study with its defaults (AF, 50-130 bpm, 5000 beats each) into results/. Builds the
## afsim program only (not the tests, benchmarks or the Python module): a first result in minutes.
study: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target afsim
	$(BUILD)/afsim study --out results

## Every test (unit, physics, CLI, fidelity, and the page's: `make web` first when emcc is there).
test: build
	@if command -v emcc > /dev/null; then $(MAKE) --no-print-directory web; fi
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

## Tests without the slow end-to-end fidelity label.
test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE fidelity

## Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer. Compiled with clang
## (SANITIZE_CXX), which compiles the instrumented library in 16 % less CPU time than GCC 12
## (132 s vs 157 s); the normal build stays GCC's, so both compilers' -Werror warnings are
## checked (BENCHMARKS.md, "CI time").
## Linked with lld (SANITIZE_LDFLAGS; Debian lld, scripts/install-deps.sh): an ASan test executable
## takes GNU ld about 0.7 s of CPU to link and lld 0.3 s, for 46 executables.
SANITIZE_CXX ?= /usr/bin/clang++
SANITIZE_LDFLAGS ?= -fuse-ld=lld
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
	  -DCMAKE_CXX_COMPILER=$(SANITIZE_CXX) -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_LDFLAGS)" \
	  -DAFSIM_SANITIZE=ON -DAFSIM_BUILD_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -LE fidelity

## libFuzzer + ASan + UBSan on four parsers (fuzz/README.md): the config loader (fuzz_config), the
## RR-file parser (fuzz_rr_file), the sweep's design file (fuzz_sweep_design) and the calibration
## file (fuzz_calibration_file), FUZZ_SECONDS/4 each. New corpus entries and crash artifacts go
## to build-fuzz/, never into the repository; any finding fails.
## FUZZ_SEED=N fixes libFuzzer's random seed (0 = a new one each run); CI uses 1, so a CI run
## replays the same mutation sequence from the committed corpus instead of a new random one.
## With JOBS > 1 the targets run two at a time (one core each), so `make fuzz` takes
## FUZZ_SECONDS/2; their logs are printed when all have finished (and stay in $(FUZZ_DIR)/).
FUZZ_SECONDS ?= 60
FUZZ_SEED ?= 0
FUZZ_DIR := build-fuzz/fuzz-run
FUZZ_TARGETS := config rr_file sweep_design calibration_file
# Seconds per target: a quarter of FUZZ_SECONDS, at least 1 (libFuzzer's 0 would mean no limit).
FUZZ_TARGET_SECONDS = $(shell s=$$(( $(FUZZ_SECONDS) / 4 )); [ $$s -ge 1 ] || s=1; echo $$s)
FUZZ_FLAGS = -max_total_time=$(FUZZ_TARGET_SECONDS) -seed=$(FUZZ_SEED) -timeout=10 \
  -max_len=16384 -print_final_stats=1
# fuzz_one NAME: runs fuzz/fuzz_NAME on its copy of fuzz/corpus/NAME/ with fuzz/NAME.dict, the
# log in $(FUZZ_DIR)/fuzz_NAME.log, crash inputs as $(FUZZ_DIR)/artifacts/NAME-*; its exit code
# in $(FUZZ_DIR)/fuzz_NAME.rc.
FUZZ_ONE = fuzz_one() { \
  UBSAN_OPTIONS=print_stacktrace=1 build-fuzz/fuzz/fuzz_$$1 $(FUZZ_DIR)/$$1-corpus \
    -dict=fuzz/$$1.dict $(FUZZ_FLAGS) -artifact_prefix=$(FUZZ_DIR)/artifacts/$$1- \
    > $(FUZZ_DIR)/fuzz_$$1.log 2>&1; echo $$? > $(FUZZ_DIR)/fuzz_$$1.rc; }
fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g" \
	  -DCMAKE_CXX_COMPILER=/usr/bin/clang++ -DAFSIM_FUZZ=ON -DAFSIM_BUILD_TESTS=OFF \
	  -DAFSIM_BUILD_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	mkdir -p $(FUZZ_DIR)/artifacts
	@for t in $(FUZZ_TARGETS); do mkdir -p $(FUZZ_DIR)/$$t-corpus; \
	  cp -L fuzz/corpus/$$t/* $(FUZZ_DIR)/$$t-corpus/; done
	@echo 'each of $(FUZZ_TARGETS): build-fuzz/fuzz/fuzz_NAME $(FUZZ_DIR)/NAME-corpus -dict=fuzz/NAME.dict $(FUZZ_FLAGS)'
	@$(FUZZ_ONE); \
	if [ $(JOBS) -gt 1 ]; then \
	  fuzz_one config & fuzz_one rr_file; wait; \
	  fuzz_one sweep_design & fuzz_one calibration_file; wait; \
	else for t in $(FUZZ_TARGETS); do fuzz_one $$t; done; fi; \
	ok=0; for t in $(FUZZ_TARGETS); do cat $(FUZZ_DIR)/fuzz_$$t.log; done; \
	for t in $(FUZZ_TARGETS); do [ "$$(cat $(FUZZ_DIR)/fuzz_$$t.rc)" -eq 0 ] || { ok=1; \
	  echo "make fuzz: FINDING in fuzz_$$t, input in $(FUZZ_DIR)/artifacts/$$t-* (see fuzz/README.md)"; }; \
	done; exit $$ok

## The page (docs/web.md): the WebAssembly module of the layers model ... simulation and the
## static site in $(WEB_BUILD)/site/ (serve it with python3 -m http.server -d build-web/site).
## Debian's emscripten (scripts/install-deps.sh) with its prebuilt system libraries (no cache
## is built); NODE_PATH lets its JavaScript optimiser find Debian's acorn when the node on PATH
## is not Debian's. -O2: the module is the build's only optimised code.
WEB_BUILD ?= build-web
export NODE_PATH ?= /usr/share/nodejs
web: deps
	emcmake cmake -S . -B $(WEB_BUILD) -DCMAKE_BUILD_TYPE=Release \
	  -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG"
	cmake --build $(WEB_BUILD) -j $(JOBS)

## Whole-run benchmark against the tight-tolerance and RK4 baselines (see BENCHMARKS.md).
bench: build
	cmake --build $(BUILD) -j $(JOBS) --target afsim_bench bench_model
	$(BUILD)/bench/afsim_bench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check:
	clang-format --dry-run -Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-asan build-fuzz $(WEB_BUILD)
