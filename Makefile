# The README's commands. Each installs what is missing, then builds into build/.
#   make demo    install, build, run `plinth demo`
#   make test    install, build, run the whole test suite through ctest
#   make build   build only (binary at build/plinth)
#   make bench   build and run the benchmarks (results in build/bench-results/)
#   make gate    the timing-regression gate; make bench-baseline updates its baseline
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
GENERATOR := $(shell command -v ninja >/dev/null 2>&1 && echo Ninja || echo "Unix Makefiles")

.PHONY: deps configure build demo test bench gate bench-baseline clean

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

clean:
	rm -rf $(BUILD_DIR)
