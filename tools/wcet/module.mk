# tools/wcet: the timing and WCET harness (tools/wcet/README.md). `make wcet` merges the host
# execution-time distributions, the aarch64 instruction counts and the firmware's stack into
# build/wcet/report.md and report.json (tools/wcet/wcet.sh).
WCET_HOST_BIN := $(HOST)/bin/gcmsc-wcet-host
$(eval $(call host_program,$(WCET_HOST_BIN),tools/wcet/host_timing.cpp,executive simenvs taskfile,-pthread))
HOST_BINS += $(WCET_HOST_BIN)
# The paper tasks' parameter sets as raw bytes for the aarch64 instruction-count program.
WCET_PARAMS_GEN := $(HOST)/bin/gcmsc-wcet-params
$(eval $(call host_program,$(WCET_PARAMS_GEN),tools/wcet/gen_params.cpp,simenvs taskfile))
# The qemu TCG plugin that counts instructions between marker addresses (host shared object).
WCET_PLUGIN := $(HOST)/lib/gcmsc_insn_plugin.so
$(WCET_PLUGIN): tools/wcet/insn_plugin.c
	@mkdir -p $(@D)
	@echo "CC   $@"
	@gcc -std=c11 -O2 -Wall -Wextra -Werror -shared -fPIC -o $@ $<

# aarch64 instruction counts: gcmsc-wcet-a64 under qemu-aarch64 with the plugin.
WCET_A64_BIN := $(A64)/bin/gcmsc-wcet-a64
WCET_A64_SRCS := tools/wcet/a64_wcet_main.cpp
$(A64)/gen/paper_params.inc: $(WCET_PARAMS_GEN) $(sort $(wildcard tasks/paper/*.toml))
	@mkdir -p $(@D)
	@$(WCET_PARAMS_GEN) $(sort $(wildcard tasks/paper/*.toml)) >$@.tmp && mv $@.tmp $@
$(call a64_obj,$(WCET_A64_SRCS)): A64_CXXFLAGS += -I$(A64)/gen
$(call a64_obj,$(WCET_A64_SRCS)): $(A64)/gen/paper_params.inc
$(eval $(call a64_program,$(WCET_A64_BIN),$(WCET_A64_SRCS),executive))

# The uplink's remote site per stage and per call in aarch64 instructions
# (test/board/uplink_a64_insn_test.sh): core's RemoteSite with the card's MAC.
UPLINK_A64_BIN := $(A64)/bin/gcmsc-uplink-a64
$(eval $(call a64_program,$(UPLINK_A64_BIN),tools/wcet/uplink_a64.cpp,executive uplinkport,$(A64_SODIUM_LIB)))

.PHONY: wcet
wcet: $(FW_ELF) $(WCET_HOST_BIN) $(WCET_A64_BIN) $(WCET_PLUGIN)
	@bash tools/wcet/wcet.sh $(O)
# make test runs the uplink count (test/board/uplink_a64_insn_test.sh) and tools/wcet/wcet.sh
# (test/tools/wcet/wcet_test.sh).
test: $(UPLINK_A64_BIN) $(WCET_HOST_BIN) $(WCET_A64_BIN) $(WCET_PLUGIN)
