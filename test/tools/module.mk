# test/tools: tools_tests (gcmsc-replay) and the tools' shell tests (*_test.sh below test/tools).
TOOLS_TEST_SRCS := $(sort $(shell find test/tools -name '*_test.cpp'))
TOOLS_TEST_BIN := $(HOST)/test/tools_tests
$(call host_obj,$(TOOLS_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR=\"$(CURDIR)\" \
  -DGCMSC_REPLAY_BIN=\"$(abspath $(REPLAY_BIN))\"
$(eval $(call host_program,$(TOOLS_TEST_BIN),$(TOOLS_TEST_SRCS),replay,$(GTEST_LIBS)))
$(TOOLS_TEST_BIN): | $(REPLAY_BIN)
TEST_BINS += $(TOOLS_TEST_BIN)

# libFuzzer targets (mk/fuzz.mk) of the tools' readers: gcmsc-umi's sequence files and session
# logs, gcmsc-replay's CSV input and gcmsc-canreplay's candump logs. Seeds: the example
# sequences, and a session log, a replay input and a candump log made by the tools themselves
# (test/fuzz/seeds, test/fuzz/README.md).
$(eval $(call fuzz_program,sequence_fuzz,test/tools/fuzz/sequence_fuzz.cpp tools/umi/sequence.cpp,\
  taskfile executive,,$(filter-out %.world.toml,$(sort $(wildcard tools/umi/examples/*.toml)))))
$(eval $(call fuzz_program,session_log_fuzz,\
  test/tools/fuzz/session_log_fuzz.cpp tools/umi/session_log_read.cpp,taskfile,,\
  $(sort $(wildcard test/fuzz/seeds/session/*))))
$(eval $(call fuzz_program,replay_csv_fuzz,test/tools/fuzz/replay_csv_fuzz.cpp,replay,,\
  $(sort $(wildcard test/fuzz/seeds/replay/*))))
$(eval $(call fuzz_program,canreplay_fuzz,test/tools/fuzz/canreplay_fuzz.cpp,canreplay,,\
  $(sort $(wildcard test/fuzz/seeds/candump/*))))
