# test/uplink/: uplink_tests (GoogleTest: wire codec, replay window, reliable link under the
# link emulator in simulated time, remote site, UDP loopback), the libFuzzer target of the
# message decoder (brief run in make test, long run in make fuzz-uplink) and shell tests
# (helpers shared by the scripts: lib.sh; umi_test.sh; sim_remote_test.sh against gcmsc-sim --remote; dual_station_test.sh, two
# gcmsc-umi monitor stations on one gcmsc-sim --remote; monitor_link_test.sh, a send and a
# monitor station over the emulated 8 s round trip, handover and session logs; link_loss_test.sh,
# send and monitor losing the link mid-task (outage, killed and restarted remotes);
# board_remote_test.sh against the
# cross-built gcmsc-board under qemu-user, skipped without it; uplink_a64_insn_test.sh, the
# remote site's work per call in aarch64 instructions, tools/wcet/uplink_a64.cpp).
# remote_bound_test.cpp counts the remote site's work per call (MAC verifies, commands, starts,
# frames): the bounds that let the card serve it in a 1 ms frame.
UPLINK_TEST_SRCS := $(sort $(wildcard test/uplink/*_test.cpp))
UPLINK_TESTS := $(HOST)/test/uplink_tests
$(eval $(call host_prog,$(UPLINK_TESTS),$(UPLINK_TEST_SRCS),$(TASKFILE_LIB) $(LINKEMU_LIB) $(UPLINK_HOST_LIB) $(CORE_LIB) $(HOSTPORT_LIB),$(TOML_LIBS) $(SODIUM_LIBS) $(GTEST_LIBS)))
TEST_BINS += $(UPLINK_TESTS)

# libFuzzer target (clang++; mk/deps-link.txt). Built with the sources it needs, not the
# GCC-built archives, so that the sanitizers see the whole decoder.
FUZZ_CXX ?= clang++
UPLINK_FUZZ := $(HOST)/fuzz/uplink_fuzz
UPLINK_FUZZ_SRCS := test/uplink/fuzz/uplink_fuzz.cpp $(sort $(wildcard core/uplink/*.cpp)) \
  core/gcmsc/validate.cpp core/geometry/geometry.cpp host_sim/uplink/sodium_mac.cpp \
  host_sim/port/assert_host.cpp
$(UPLINK_FUZZ): $(UPLINK_FUZZ_SRCS) $(wildcard core/uplink/*.hpp) core/gcmsc/params.hpp
	@mkdir -p $(@D)
	@echo "FUZZ $@"
	@$(FUZZ_CXX) -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	  -I. $(EIGEN_INC) -o $@ $(UPLINK_FUZZ_SRCS) $(SODIUM_LIBS)
HOST_BINS += $(UPLINK_FUZZ)

# make fuzz-uplink [UPLINK_FUZZ_TIME=600]: a long run with a corpus kept in $(O)/fuzz/uplink-corpus.
UPLINK_FUZZ_TIME ?= 600
.PHONY: fuzz-uplink
fuzz-uplink: $(UPLINK_FUZZ)
	@mkdir -p $(O)/fuzz/uplink-corpus
	$(UPLINK_FUZZ) -max_total_time=$(UPLINK_FUZZ_TIME) -print_final_stats=1 $(O)/fuzz/uplink-corpus
# Join the project's `make fuzz` (test/drivers defines it with fuzz-can).
.PHONY: fuzz
fuzz: fuzz-uplink
