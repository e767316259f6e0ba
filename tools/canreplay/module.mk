CANREPLAY_BIN := $(HOST)/bin/gcmsc-canreplay
$(eval $(call host_program,$(CANREPLAY_BIN),tools/canreplay/main.cpp,cansim))
HOST_BINS += $(CANREPLAY_BIN)
