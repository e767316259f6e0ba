# tools/umi/: gcmsc-umi, the operator station (sequence files, send over the uplink, session
# logs). Uses toml++ (through tools/taskfile), libsodium (host_sim/uplink) and host_sim's
# runner with MuJoCo (simulate).
UMI_SRCS := $(sort $(wildcard tools/umi/*.cpp))
UMI_BIN := $(HOST)/bin/gcmsc-umi
$(call host_obj,$(UMI_SRCS)): FLAGS_tools += $(TOML_CFLAGS)
# simulate: host_sim's runner on the MuJoCo plant (host_sim/sim, envs, plant, CAN layer).
UMI_SIM_LIBS := $(SIMRUN_LIB) $(HOST)/lib/libgcmsc_executive.a $(HOST)/lib/libgcmsc_simenvs.a $(HOST)/lib/libgcmsc_simplant.a $(SIM_CAN_LIBS)
$(eval $(call host_prog,$(UMI_BIN),$(UMI_SRCS),$(UMI_SIM_LIBS) $(TASKFILE_LIB) $(LINKEMU_LIB) $(UPLINK_HOST_LIB) $(CORE_LIB) $(HOSTPORT_LIB),$(TOML_LIBS) $(SODIUM_LIBS) -lmujoco))
HOST_BINS += $(UMI_BIN)
