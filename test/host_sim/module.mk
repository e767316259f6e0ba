# test/host_sim/: host_sim_tests, one GoogleTest binary for everything below test/host_sim (the
# plant, the scenes, the simulated CAN bus, the task-file library, the runner and the uplink's
# host ports); every test runs in seconds.
HOSTSIM_TEST_SRCS := $(sort $(shell find test/host_sim -name '*_test.cpp' -not -path 'test/host_sim/live/*'))
HOSTSIM_TEST_BIN := $(HOST)/test/host_sim_tests
# The tests read tasks/paper/ and run gcmsc-canreplay: give them absolute paths.
$(call host_obj,$(HOSTSIM_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR=\"$(CURDIR)\" \
  -DGCMSC_CANREPLAY_BIN=\"$(abspath $(CANREPLAY_BIN))\"
$(eval $(call host_program,$(HOSTSIM_TEST_BIN),$(HOSTSIM_TEST_SRCS),simrun simview uplink_host,$(GTEST_LIBS)))
$(HOSTSIM_TEST_BIN): | $(CANREPLAY_BIN)
TEST_BINS += $(HOSTSIM_TEST_BIN)

# test/host_sim/live/: live_tests, host_sim/live (gcmsc-sim --live) without a device; its own
# binary because it links SDL2 (live_test.sh runs gcmsc-sim --live with a virtual joystick).
LIVE_TEST_SRCS := $(sort $(wildcard test/host_sim/live/*_test.cpp))
$(call host_obj,$(LIVE_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR=\"$(CURDIR)\"
$(eval $(call host_program,$(HOST)/test/live_tests,$(LIVE_TEST_SRCS),simlive,$(GTEST_LIBS)))
TEST_BINS += $(HOST)/test/live_tests

# `make variants`: the whole variant suite (test/host_sim/variants/variants.py: every paper task
# with nearby values of its defining parameters, 10 ms and 1 ms, on all cores); make test runs
# its subset (variants_test.sh).
.PHONY: variants
variants: $(SIM_BIN)
	@python3 test/host_sim/variants/variants.py --bin $(SIM_BIN) -j $$(nproc)

# libFuzzer targets (mk/fuzz.mk) of the task-file loader and the world-file reader, seeded with
# the tree's task and world files.
$(eval $(call fuzz_program,taskfile_fuzz,test/host_sim/fuzz/taskfile_fuzz.cpp,taskfile,,\
  $(sort $(wildcard tasks/paper/*.toml))))
$(eval $(call fuzz_program,world_fuzz,test/host_sim/fuzz/world_fuzz.cpp,simrun,,\
  $(sort $(wildcard tools/umi/examples/*.world.toml))))
