# GCMSC root Makefile (GNU Make). Out-of-tree builds under $(O)/<target>/.
# Each part of the tree adds itself through its own module.mk; each target
# (host, aarch64 card, Cortex-M7 firmware) has its own rules file in mk/.
#
#   make deps          install missing Debian packages (idempotent)
#   make all           build everything for the host
#   make test          build and run every test (prints "N passed, N failed"); builds the
#                      benchmarks too, so that they keep compiling (it does not run them)
#   make bench         Google Benchmark suites
#   make sim           the main job: the paper's tasks in simulation
#   make format-check  clang-format dry run over the tree
#   make clean
SHELL := /bin/bash
.DEFAULT_GOAL := all
O ?= build
HOST := $(O)/host

include mk/toolchain-host.mk
include mk/rules.mk

# Filled in by the module.mk files.
HOST_LIBS :=
HOST_BINS :=
TEST_BINS :=
TEST_SCRIPTS :=
BENCH_BINS :=

include core/module.mk
include host_sim/module.mk
include drivers/module.mk
include board/module.mk
include tools/module.mk
include test/module.mk
# Cross targets (aarch64 card, Cortex-M7 firmware, WCET): make cross, make firmware, make wcet.
include mk/cross.mk

.PHONY: all deps test bench sim clean format-check
all: deps-check $(HOST_LIBS) $(HOST_BINS) $(TEST_BINS) $(BENCH_BINS)

deps:
	@bash mk/deps.sh

# Fast check so that 'make all' on a fresh machine says what to do.
.PHONY: deps-check
deps-check:
	@bash mk/deps.sh --check || bash mk/deps.sh

test: deps-check $(TEST_BINS) $(HOST_BINS) $(BENCH_BINS)
	@TEST_LOG_DIR=$(O)/test-logs GCMSC_BIN_DIR=$(HOST)/bin bash test/run.sh $(TEST_BINS) $(TEST_SCRIPTS)

bench: deps-check $(BENCH_BINS)
	@for b in $(BENCH_BINS); do echo "== $$b"; $$b --benchmark_min_time=0.2 || exit 1; done

format-check:
	@files=$$(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc'); \
	  clang-format --dry-run --Werror $$files && echo "format-check: $$(echo $$files | wc -w) files clean"

# Until host_sim exists (issue #4) 'make sim' runs a kinematics demo. host_sim's module.mk
# replaces this by defining SIM_RECIPE_DEFINED and its own 'sim' rule.
ifndef SIM_RECIPE_DEFINED
sim: deps-check $(KIN_BIN)
	@echo "make sim: host_sim is not built yet; running the PUMA 560 kinematics demo instead."
	@for q in "0 0 0 0 0 0" "0 1.5708 -1.5708 0 0 0" "0 0.7854 3.1416 0 0.7854 0"; do \
	  echo "gcmsc-kin fk $$q"; $(KIN_BIN) fk $$q; done
endif

clean:
	rm -rf $(O)

-include $(shell find $(O) -name '*.d' 2>/dev/null)
