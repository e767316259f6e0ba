# tools/canreplay: gcmsc-canreplay LOG, a candump log through the drivers (the reader is a
# library so that its libFuzzer target, test/tools/fuzz, runs the same code).
$(eval $(call library,canreplay,tools/canreplay/candump_replay.cpp,cansim devemu candrv core,))
CANREPLAY_BIN := $(HOST)/bin/gcmsc-canreplay
$(eval $(call host_program,$(CANREPLAY_BIN),tools/canreplay/main.cpp,canreplay))
HOST_BINS += $(CANREPLAY_BIN)
