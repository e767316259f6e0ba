# tools/replay: gcmsc-replay TASK.toml INPUT.csv, the primitive open-loop on recorded inputs.
$(eval $(call library,replay,tools/replay/replay.cpp,taskfile core,))
REPLAY_BIN := $(HOST)/bin/gcmsc-replay
$(eval $(call host_program,$(REPLAY_BIN),tools/replay/main.cpp,replay))
HOST_BINS += $(REPLAY_BIN)
