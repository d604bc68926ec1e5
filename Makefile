# The README's commands. Each installs what is missing, then builds into build/.
#   make demo    install, build, run `plinth demo`
#   make test    install, build, run the whole test suite through ctest
#   make build   build only (binary at build/plinth)
#   make bench   build and run the benchmarks (results in build/bench-results/)
#   make gate    the timing-regression gate; make bench-baseline updates its baseline
#   make sanitize  ASan+UBSan build (clang, build-asan/): the tests it covers, the fuzz inputs
#   make fuzz      the libFuzzer targets for FUZZ_SECONDS each (default 600) in build-asan/
#   make tsan      TSan build (clang, build-tsan/): the tests of the parallel code
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

SAN_DIR ?= build-asan
TSAN_DIR ?= build-tsan
FUZZ_SECONDS ?= 600
FUZZERS := fuzz_load_model fuzz_read_pcd fuzz_sweep_spec fuzz_cache_entry
CLANG := -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
# tests too slow under a sanitizer for CI, and what they cover is covered by others there:
# the 10,000-pose reach check, the 200-model sweep, the demo, MPI, and the headless browser
SAN_SKIP := ReachMap|SweepOfEveryPsbModel|Demo|Mpirun|Chromium|SharedDatasets|RealData
# under TSan: the tests that run code on two threads, without the slowest reach map ones
TSAN_SKIP := ReachMap.HoldsThePoses|ReachMap.BinsAndCoordinates|RealData

.PHONY: deps configure build demo test bench gate bench-baseline sanitize fuzz tsan clean

deps:
	@.ci/install-deps

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

configure: $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: deps
	@$(MAKE) --no-print-directory build
	$(BUILD_DIR)/plinth demo

test: deps
	@$(MAKE) --no-print-directory build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: deps
	@$(MAKE) --no-print-directory build
	cmake --build $(BUILD_DIR) --target bench-run

# the timing-regression gate (callgrind counts per stage against bench/gate_baseline.txt)
gate: deps
	@$(MAKE) --no-print-directory configure
	cmake --build $(BUILD_DIR) --target plinth_gate
	bench/gate.sh --build $(BUILD_DIR)

# a new baseline for the gate, on purpose: say why in the commit
bench-baseline: deps
	@$(MAKE) --no-print-directory configure
	cmake --build $(BUILD_DIR) --target plinth_gate
	bench/gate.sh --build $(BUILD_DIR) --update

$(SAN_DIR)/CMakeCache.txt:
	cmake -S . -B $(SAN_DIR) -G "$(GENERATOR)" $(CLANG) -DPLINTH_SANITIZE=address,undefined \
	  -DPLINTH_FUZZ=ON

$(TSAN_DIR)/CMakeCache.txt:
	cmake -S . -B $(TSAN_DIR) -G "$(GENERATOR)" $(CLANG) -DPLINTH_SANITIZE=thread

# ASan+UBSan: the tests of the readers, caches, stores, sweeps, CLI and kernels, then every fuzz
# seed and regression input once
sanitize: deps
	@$(MAKE) --no-print-directory $(SAN_DIR)/CMakeCache.txt
	cmake --build $(SAN_DIR) -j $(JOBS) --target plinth plinth_tests plinth_fuzz_seeds $(FUZZERS)
	cd $(SAN_DIR) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -E '$(SAN_SKIP)'
	tests/fuzz/run.sh --build $(SAN_DIR) --replay

fuzz: deps
	@$(MAKE) --no-print-directory $(SAN_DIR)/CMakeCache.txt
	cmake --build $(SAN_DIR) -j $(JOBS) --target plinth_fuzz_seeds $(FUZZERS)
	tests/fuzz/run.sh --build $(SAN_DIR) --seconds $(FUZZ_SECONDS)

tsan: deps
	@$(MAKE) --no-print-directory $(TSAN_DIR)/CMakeCache.txt
	cmake --build $(TSAN_DIR) -j $(JOBS) --target plinth plinth_tests
	cd $(TSAN_DIR) && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/tsan.supp" \
	  ctest --output-on-failure -j $(JOBS) -E '$(TSAN_SKIP)'

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR) $(TSAN_DIR)
