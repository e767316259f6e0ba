# GCMSC root Makefile (GNU Make). Out-of-tree builds under $(O)/<target>/.
# Each part of the tree declares its libraries and programs in its own module.mk (mk/rules.mk
# says how); the targets' rules are in board/linux/module.mk (aarch64 card) and
# board/firmware/module.mk (Cortex-M7 firmware).
#
#   make deps          install missing Debian packages (idempotent)
#   make all           build everything for the host
#   make test          build and run every test (prints "N passed, N failed"); builds the
#                      benchmarks too, so that they keep compiling (it does not run them)
#   make bench         Google Benchmark suites
#   make sim           the main job: the paper's tasks in simulation
#   make cross         the aarch64 card's binaries and cross-built unit tests
#   make firmware      the Cortex-M7 self-test image
#   make wcet          instruction counts and stack per executive task
#   make fuzz          the libFuzzer targets, FUZZ_TIME seconds (or FUZZ_RUNS executions) each
#   make mutation      plant one-line bugs in a copy of the tree; the unit suites must catch each
#   make format-check  clang-format dry run over the tree
#   make test SAN=1    the host suite with every host program built with AddressSanitizer and
#                      UndefinedBehaviorSanitizer, in build/san (docs/testing.md; what it
#                      leaves out: below)
#   make test-tsan     the host's one threaded program under ThreadSanitizer, in build/tsan
#   make clean
# Builds in parallel on every core unless -j is given (make -j1 builds serially).
SHELL := /bin/bash
.DEFAULT_GOAL := all
# SAN=1: every host object and program with ASan and UBSan (-fno-sanitize-recover=all: the first
# report fails the program), at -O1 so that reports point at the source, in a build directory of
# its own. The cross and firmware builds are the same as without, so they stay in build/ (shared
# with the plain build, not built twice): CROSS_O is where they go.
# SAN=thread: the same with ThreadSanitizer, in build/tsan (make test-tsan).
ifeq ($(SAN),1)
O ?= build/san
CROSS_O ?= build
HOST_OPT ?= -O1 -g -fno-omit-frame-pointer
endif
ifeq ($(SAN),thread)
O ?= build/tsan
HOST_OPT ?= -O1 -g -fno-omit-frame-pointer
endif
O ?= build
CROSS_O ?= $(O)
HOST := $(O)/host
# A -j on the command line overrides this.
MAKEFLAGS += -j$(shell nproc)

include mk/toolchain-host.mk
# No vptr check: it needs the RTTI that core/, drivers/, executive/ and board/ are built without
# (a test's check of a driver's class would name its missing typeinfo).
# No maybe-uninitialized warning: under ASan at -O1 GCC 12 reports one inside libstdc++'s
# std::regex (a std::function moved in _NFA::_M_insert_subexpr_end), which the plain build does
# not; the plain build keeps the warning for the project's own code.
ifeq ($(SAN),1)
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all \
  -Wno-maybe-uninitialized
endif
ifeq ($(SAN),thread)
SAN_FLAGS := -fsanitize=thread
endif
HOST_CXXFLAGS_COMMON += $(SAN_FLAGS)
HOST_LDFLAGS += $(SAN_FLAGS)
include mk/toolchain-aarch64.mk
include mk/toolchain-cortexm7.mk
include mk/rules.mk
include mk/fuzz.mk
include mk/cross-rules.mk

# Filled in by the module.mk files.
HOST_LIBS :=
HOST_BINS :=
TEST_BINS :=
TEST_SCRIPTS :=
BENCH_BINS :=

# In dependency order (docs/architecture.md): a module names only libraries declared above it.
include core/module.mk
include drivers/module.mk
include executive/module.mk
include host_sim/module.mk
include board/module.mk
include tools/module.mk
include test/module.mk

# SAN=1 runs the host's code under the sanitizers and leaves out what would only repeat the plain
# make test: the libFuzzer targets (built with ASan and UBSan whatever SAN says, mk/fuzz.mk; their
# brief runs are in the plain suite), the benchmarks (built, never run, by make test) and the
# scripts that run only cross-built programs under qemu (test/board, the WCET counts, the
# SocketCAN guest, whose program is static: the same binaries as in the plain run).
ifeq ($(SAN),1)
HOST_BINS := $(filter-out $(HOST)/fuzz/%,$(HOST_BINS))
BENCH_BINS :=
TEST_SCRIPTS := $(filter-out test/board/%.sh test/tools/wcet/wcet_test.sh \
  test/drivers/qemu/socketcan_qemu_test.sh %fuzz_brief_test.sh,$(TEST_SCRIPTS))
endif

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

# The host's threads: gcmsc-wcet-host's stress spinners beside the timed primitive (every other
# host program, the stations' consoles and UDP receive loops included, is one thread polling its
# sockets and stdin). ThreadSanitizer watches one stress run of it; any report fails.
.PHONY: test-tsan
test-tsan: deps-check
	@$(MAKE) --no-print-directory SAN=thread build/tsan/host/bin/gcmsc-wcet-host
	@mkdir -p build/tsan/test-logs
	TSAN_OPTIONS=halt_on_error=1:exitcode=66 build/tsan/host/bin/gcmsc-wcet-host --frames 3000 \
	  --stress-threads 2 --conditions plain,stress tasks/paper/door_open_auto.toml \
	  >build/tsan/test-logs/wcet-host.json 2>build/tsan/test-logs/wcet-host.log \
	  && echo "test-tsan: gcmsc-wcet-host clean under ThreadSanitizer" \
	  || { tail -40 build/tsan/test-logs/wcet-host.log; exit 1; }

bench: deps-check $(BENCH_BINS)
	@for b in $(BENCH_BINS); do echo "== $$b"; $$b --benchmark_min_time=0.2 || exit 1; done

format-check:
	@files=$$(git ls-files '*.cpp' '*.hpp' '*.h' '*.cc'); \
	  clang-format --dry-run --Werror $$files && echo "format-check: $$(echo $$files | wc -w) files clean"

clean:
	rm -rf $(O)

-include $(shell find $(O) -name '*.d' 2>/dev/null)
