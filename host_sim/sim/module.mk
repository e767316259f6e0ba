# host_sim/sim/: the gcmsc-sim runner (library + program) and `make sim`.
SIMRUN_SRCS := host_sim/sim/runner.cpp host_sim/sim/world.cpp
# world.cpp reads world files with toml++ (tools/taskfile/module.mk's TOML_CFLAGS, spelled out:
# that file is included after this one).
$(call host_obj,host_sim/sim/world.cpp): FLAGS_host_sim += -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1
SIMRUN_LIB := $(HOST)/lib/libgcmsc_simrun.a
$(eval $(call host_lib,$(SIMRUN_LIB),$(SIMRUN_SRCS)))
SIM_BIN := $(HOST)/bin/gcmsc-sim
# The CAN path: host_sim/can (included before) and drivers/ (included after host_sim/), by path.
SIM_CAN_LIBS := $(HOST)/lib/libgcmsc_cansim.a $(HOST)/lib/libgcmsc_candrv.a
# The task-file library is defined in tools/ (included after host_sim/): name it by path here.
SIM_TASKFILE_LIB := $(HOST)/lib/libgcmsc_taskfile.a
# --remote: core's RemoteSite over UDP (host_sim/uplink, tools/linkemu, libsodium).
SIM_UPLINK_LIBS := $(HOST)/lib/libgcmsc_uplink_host.a $(HOST)/lib/libgcmsc_linkemu.a
$(eval $(call host_prog,$(SIM_BIN),host_sim/sim/main.cpp host_sim/sim/remote.cpp,$(SIMRUN_LIB) $(HOST)/lib/libgcmsc_executive.a $(SIM_TASKFILE_LIB) $(HOST)/lib/libgcmsc_simenvs.a $(HOST)/lib/libgcmsc_simplant.a $(SIM_CAN_LIBS) $(SIM_UPLINK_LIBS) $(CORE_LIB) $(HOSTPORT_LIB),-lmujoco -ltomlplusplus -lsodium))
HOST_BINS += $(SIM_BIN)

# `make sim`: every task of tasks/paper/, figures (gnuplot) and $(O)/sim/REPORT.md.
SIM_RECIPE_DEFINED := 1
SIM_OUT := $(O)/sim
.PHONY: sim
sim: deps-check $(SIM_BIN)
	@bash tools/plot/make_sim.sh $(SIM_BIN) $(SIM_OUT) tasks/paper
