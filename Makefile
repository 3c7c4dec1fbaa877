# Thin wrapper over CMake. `make study` and `make test` are the two commands of README.md.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps build study test test-fast sanitize bench format format-check clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

## The paper's study with its defaults (AF, 50-130 bpm, 5000 beats each) into results/.
study: build
	$(BUILD)/afsim study --out results

## Every test (unit, physics, CLI, fidelity).
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

## Tests without the slow end-to-end fidelity label.
test-fast: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE fidelity

## Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
	  -DAFSIM_SANITIZE=ON -DAFSIM_BUILD_BENCH=OFF
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -LE fidelity

## Whole-run benchmark against the tight-tolerance and RK4 baselines (see BENCHMARKS.md).
bench: build
	cmake --build $(BUILD) -j $(JOBS) --target afsim_bench bench_model
	$(BUILD)/bench/afsim_bench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

format-check:
	clang-format --dry-run -Werror $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) build-asan
