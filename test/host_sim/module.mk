# test/host_sim/: tests of the MuJoCo plant, the task environments, the servo on the plant and
# the gcmsc-sim runner. One GoogleTest binary; every test runs in seconds.
HOSTSIM_TEST_SRCS := $(sort $(wildcard test/host_sim/*_test.cpp))
HOSTSIM_TEST_BIN := $(HOST)/test/host_sim_tests
$(eval $(call host_prog,$(HOSTSIM_TEST_BIN),$(HOSTSIM_TEST_SRCS),$(SIMRUN_LIB) $(HOST)/lib/libgcmsc_executive.a $(SIM_TASKFILE_LIB) $(SIMENVS_LIB) $(SIMPLANT_LIB) $(SIM_CAN_LIBS) $(CORE_LIB) $(HOSTPORT_LIB),$(MUJOCO_LIBS) -ltomlplusplus $(GTEST_LIBS)))
TEST_BINS += $(HOSTSIM_TEST_BIN)
