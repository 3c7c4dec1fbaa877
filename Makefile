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

## libFuzzer + ASan + UBSan on the config loader (fuzz_config) and the RR-file parser
## (fuzz_rr_file), FUZZ_SECONDS/2 each (fuzz/README.md). New corpus entries and crash artifacts
## go to build-fuzz/, never into the repository; any finding fails.
## FUZZ_SEED=N fixes libFuzzer's random seed (0 = a new one each run); CI uses 1, so a CI run
## replays the same mutation sequence from the committed corpus instead of a new random one.
## With JOBS > 1 the two targets run side by side (one core each), so `make fuzz` takes
## FUZZ_SECONDS/2; their logs are printed when both have finished (and stay in $(FUZZ_DIR)/).
FUZZ_SECONDS ?= 60
FUZZ_SEED ?= 0
FUZZ_DIR := build-fuzz/fuzz-run
# Seconds per target: half of FUZZ_SECONDS, at least 1 (libFuzzer's 0 would mean no limit).
FUZZ_TARGET_SECONDS = $(shell s=$$(( $(FUZZ_SECONDS) / 2 )); [ $$s -ge 1 ] || s=1; echo $$s)
FUZZ_FLAGS = -max_total_time=$(FUZZ_TARGET_SECONDS) -seed=$(FUZZ_SEED) -timeout=10 \
  -max_len=16384 -print_final_stats=1
FUZZ_CONFIG = UBSAN_OPTIONS=print_stacktrace=1 build-fuzz/fuzz/fuzz_config $(FUZZ_DIR)/corpus \
  -dict=fuzz/config.dict $(FUZZ_FLAGS) -artifact_prefix=$(FUZZ_DIR)/artifacts/
FUZZ_RR_FILE = UBSAN_OPTIONS=print_stacktrace=1 build-fuzz/fuzz/fuzz_rr_file \
  $(FUZZ_DIR)/rr_file-corpus -dict=fuzz/rr_file.dict $(FUZZ_FLAGS) \
  -artifact_prefix=$(FUZZ_DIR)/artifacts/rr_file-
fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g" \
	  -DCMAKE_CXX_COMPILER=/usr/bin/clang++ -DAFSIM_FUZZ=ON -DAFSIM_BUILD_TESTS=OFF \
	  -DAFSIM_BUILD_BENCH=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_config fuzz_rr_file
	mkdir -p $(FUZZ_DIR)/corpus $(FUZZ_DIR)/rr_file-corpus $(FUZZ_DIR)/artifacts
	cp -L fuzz/corpus/config/* $(FUZZ_DIR)/corpus/
	cp -L fuzz/corpus/rr_file/* $(FUZZ_DIR)/rr_file-corpus/
	@echo '$(FUZZ_CONFIG)'; echo '$(FUZZ_RR_FILE)'
	@config() { $(FUZZ_CONFIG) > $(FUZZ_DIR)/fuzz_config.log 2>&1; }; \
	rr_file() { $(FUZZ_RR_FILE) > $(FUZZ_DIR)/fuzz_rr_file.log 2>&1; }; \
	if [ $(JOBS) -gt 1 ]; then \
	  config & pid=$$!; rr_file; rr_file_rc=$$?; wait $$pid; config_rc=$$?; \
	else config; config_rc=$$?; rr_file; rr_file_rc=$$?; fi; \
	cat $(FUZZ_DIR)/fuzz_config.log $(FUZZ_DIR)/fuzz_rr_file.log; \
	[ $$config_rc -eq 0 ] || echo "make fuzz: FINDING in fuzz_config, input in $(FUZZ_DIR)/artifacts/ (see fuzz/README.md)"; \
	[ $$rr_file_rc -eq 0 ] || echo "make fuzz: FINDING in fuzz_rr_file, input in $(FUZZ_DIR)/artifacts/rr_file-* (see fuzz/README.md)"; \
	[ $$config_rc -eq 0 ] && [ $$rr_file_rc -eq 0 ]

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
