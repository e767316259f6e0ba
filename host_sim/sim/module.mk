# host_sim/sim/: the runner (library), gcmsc-sim and `make sim`.
SIMRUN_SRCS := $(filter-out host_sim/sim/main.cpp host_sim/sim/remote.cpp,$(sort $(wildcard host_sim/sim/*.cpp)))
$(call host_obj,host_sim/sim/world.cpp): FLAGS_host_sim += $(TOML_CFLAGS)
$(eval $(call library,simrun,$(SIMRUN_SRCS),executive taskfile simenvs simplant cansim candrv core,))
# The view (host_sim/view) draws the runner's states and live (host_sim/live) takes the hand
# controller from an input device: both declared between the runner and gcmsc-sim.
include host_sim/view/module.mk
include host_sim/live/module.mk
SIM_BIN := $(HOST)/bin/gcmsc-sim
$(eval $(call host_program,$(SIM_BIN),host_sim/sim/main.cpp host_sim/sim/remote.cpp,simview simlive simrun uplink_host))
HOST_BINS += $(SIM_BIN)

# `make sim`: every task of tasks/paper/ and tasks/field/, figures (gnuplot) and $(O)/sim/REPORT.md.
SIM_OUT := $(O)/sim
.PHONY: sim
sim: deps-check $(SIM_BIN) $(RENDER_BIN)
	@bash tools/plot/make_sim.sh $(SIM_BIN) $(SIM_OUT) tasks/paper tasks/field
