# tools/umi/: gcmsc-umi, the operator station (sequence files, simulate with host_sim's runner,
# send over the uplink, session logs).
UMI_SRCS := $(sort $(wildcard tools/umi/*.cpp))
UMI_BIN := $(HOST)/bin/gcmsc-umi
$(call host_obj,$(UMI_SRCS)): FLAGS_tools += $(TOML_CFLAGS)
$(eval $(call host_program,$(UMI_BIN),$(UMI_SRCS),simrun uplink_host))
HOST_BINS += $(UMI_BIN)
