# The README's commands. Each installs what is missing, then builds into build/.
#   make demo    install, build, run `plinth demo`
#   make test    install, build, run the whole test suite through ctest
#   make build   build only (binary at build/plinth)
#   make bench   build and run the benchmarks (results in build/bench-results/)
#   make gate    the timing-regression gate; make bench-baseline updates its baseline
#   make sanitize  ASan+UBSan build (clang, build-asan/): the tests it covers (CI runs it)
#   make fuzz      the libFuzzer targets for FUZZ_SECONDS each (default 600), built in build-fuzz/
#   make tsan      TSan build (clang, build-tsan/): the tests of the parallel code
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

SAN_DIR ?= build-asan
TSAN_DIR ?= build-tsan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZERS := fuzz_load_model fuzz_read_pcd fuzz_sweep_spec fuzz_cache_entry
CLANG := -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
# sanitized tests: -O1 with line tables (cheaper to build than -O2 -g) and assertions on
# (Eigen's index checks among them); the fuzzers: -O2, for inputs per second
SAN_FLAGS := -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_C_FLAGS_SANITIZE="-O1 -gline-tables-only" \
  -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -gline-tables-only"
SAN_ENV := ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp \
  UBSAN_OPTIONS=print_stacktrace=1
# tests too slow under a sanitizer for CI, and what they cover is covered by others there:
# the 10,000-pose reach check, the 200-model sweep, the random kills (SQLite's durability, not
# memory: the SIGTERM, full-disk and read-only runs stay), the demo, MPI, the headless browser
# and the shared datasets' large models; and cluster_calls' runs (a bench tool these builds do
# not make)
SAN_SKIP := ClusterCalls\.|ReachMap\.|SweepOfEveryPsbModel|SweepKilledAndResumed|Demo|Mpirun|Chromium|SharedDatasets|RealData
# under TSan: the tests that run code on two threads, without the slowest reach map ones (nor
# cluster_calls')
TSAN_SKIP := ClusterCalls\.|ReachMap.HoldsThePoses|ReachMap.BinsAndCoordinates|RealData

.PHONY: deps configure build demo test bench gate bench-baseline sanitize fuzz tsan clean

deps:
	@.ci/install-deps

# (a failed configure, say before `make deps`, leaves a cache behind: drop it, so that the next
# run configures again instead of failing to find the build files)
$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -G "$(GENERATOR)" -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) || \
	  { rm -f $(BUILD_DIR)/CMakeCache.txt; exit 1; }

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
	cmake -S . -B $(SAN_DIR) -G "$(GENERATOR)" $(CLANG) $(SAN_FLAGS) \
	  -DPLINTH_SANITIZE=address,undefined || { rm -f $(SAN_DIR)/CMakeCache.txt; exit 1; }

$(TSAN_DIR)/CMakeCache.txt:
	cmake -S . -B $(TSAN_DIR) -G "$(GENERATOR)" $(CLANG) $(SAN_FLAGS) -DPLINTH_SANITIZE=thread || \
	  { rm -f $(TSAN_DIR)/CMakeCache.txt; exit 1; }

$(FUZZ_DIR)/CMakeCache.txt:
	cmake -S . -B $(FUZZ_DIR) -G "$(GENERATOR)" $(CLANG) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DPLINTH_SANITIZE=address,undefined -DPLINTH_FUZZ=ON || \
	  { rm -f $(FUZZ_DIR)/CMakeCache.txt; exit 1; }

# ASan+UBSan: the tests of the readers, caches, stores, sweeps, CLI and kernels (the fuzzers'
# regression inputs among them)
sanitize: deps
	@$(MAKE) --no-print-directory $(SAN_DIR)/CMakeCache.txt
	cmake --build $(SAN_DIR) -j $(JOBS) --target plinth plinth_tests
	cd $(SAN_DIR) && $(SAN_ENV) ctest --output-on-failure -j $(JOBS) -E '$(SAN_SKIP)'

fuzz: deps
	@$(MAKE) --no-print-directory $(FUZZ_DIR)/CMakeCache.txt
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target plinth_fuzz_seeds $(FUZZERS)
	tests/fuzz/run.sh --build $(FUZZ_DIR) --seconds $(FUZZ_SECONDS)

tsan: deps
	@$(MAKE) --no-print-directory $(TSAN_DIR)/CMakeCache.txt
	cmake --build $(TSAN_DIR) -j $(JOBS) --target plinth plinth_tests
	cd $(TSAN_DIR) && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/sanitizers/tsan.supp" \
	  ctest --output-on-failure -j $(JOBS) -E '$(TSAN_SKIP)'

clean:
	rm -rf $(BUILD_DIR) $(SAN_DIR) $(TSAN_DIR) $(FUZZ_DIR)
