# test/host_sim/: host_sim_tests, one GoogleTest binary for everything below test/host_sim (the
# plant, the scenes, the simulated CAN bus, the task-file library, the runner and the uplink's
# host ports); every test runs in seconds.
HOSTSIM_TEST_SRCS := $(sort $(shell find test/host_sim -name '*_test.cpp'))
HOSTSIM_TEST_BIN := $(HOST)/test/host_sim_tests
# The tests read tasks/paper/ and run gcmsc-canreplay: give them absolute paths.
$(call host_obj,$(HOSTSIM_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR=\"$(CURDIR)\" \
  -DGCMSC_CANREPLAY_BIN=\"$(abspath $(CANREPLAY_BIN))\"
$(eval $(call host_program,$(HOSTSIM_TEST_BIN),$(HOSTSIM_TEST_SRCS),simrun uplink_host,$(GTEST_LIBS)))
$(HOSTSIM_TEST_BIN): | $(CANREPLAY_BIN)
TEST_BINS += $(HOSTSIM_TEST_BIN)

# `make variants`: the whole variant suite (test/host_sim/variants/variants.py: every paper task
# with nearby values of its defining parameters, 10 ms and 1 ms, on all cores); make test runs
# its subset (variants_test.sh).
.PHONY: variants
variants: $(SIM_BIN)
	@python3 test/host_sim/variants/variants.py --bin $(SIM_BIN) -j $$(nproc)
