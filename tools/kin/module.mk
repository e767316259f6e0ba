KIN_BIN := $(HOST)/bin/gcmsc-kin
$(eval $(call host_program,$(KIN_BIN),tools/kin/main.cpp,core))
HOST_BINS += $(KIN_BIN)
