# tools/wcet: gcmsc-wcet-host, the host execution-time distributions of the executive's tasks
# (make wcet; tools/wcet/wcet.sh merges them into build/wcet/report.md and report.json).
WCET_HOST_BIN := $(HOST)/bin/gcmsc-wcet-host
# Both host programs take each task's start posture from its host_sim scene (scene_start.hpp).
$(eval $(call host_prog,$(WCET_HOST_BIN),tools/wcet/host_timing.cpp,$(EXEC_LIB) $(SIMENVS_LIB) $(SIMPLANT_LIB) $(TASKFILE_LIB) $(CORE_LIB) $(HOSTPORT_LIB),$(MUJOCO_LIBS) $(TOML_LIBS) -pthread))
HOST_BINS += $(WCET_HOST_BIN)
# The paper tasks' parameter sets as raw bytes for the aarch64 instruction-count program.
WCET_PARAMS_GEN := $(HOST)/bin/gcmsc-wcet-params
$(eval $(call host_prog,$(WCET_PARAMS_GEN),tools/wcet/gen_params.cpp,$(SIMENVS_LIB) $(SIMPLANT_LIB) $(TASKFILE_LIB) $(CORE_LIB) $(HOSTPORT_LIB),$(MUJOCO_LIBS) $(TOML_LIBS)))
# The qemu TCG plugin that counts instructions between marker addresses (host shared object).
WCET_PLUGIN := $(HOST)/lib/gcmsc_insn_plugin.so
$(WCET_PLUGIN): tools/wcet/insn_plugin.c
	@mkdir -p $(@D)
	@echo "CC   $@"
	@gcc -std=c11 -O2 -Wall -Wextra -Werror -shared -fPIC -o $@ $<
