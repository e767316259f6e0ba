# test/tools: tools_tests (gcmsc-replay) and the tools' shell tests (*_test.sh below test/tools).
TOOLS_TEST_SRCS := $(sort $(shell find test/tools -name '*_test.cpp'))
TOOLS_TEST_BIN := $(HOST)/test/tools_tests
$(call host_obj,$(TOOLS_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR=\"$(CURDIR)\" \
  -DGCMSC_REPLAY_BIN=\"$(abspath $(REPLAY_BIN))\"
$(eval $(call host_program,$(TOOLS_TEST_BIN),$(TOOLS_TEST_SRCS),replay,$(GTEST_LIBS)))
$(TOOLS_TEST_BIN): | $(REPLAY_BIN)
TEST_BINS += $(TOOLS_TEST_BIN)
