# tools/umi/: gcmsc-umi, the operator station (sequence files, simulate with host_sim's runner,
# send over the uplink, session logs).
UMI_SRCS := $(sort $(wildcard tools/umi/*.cpp))
UMI_BIN := $(HOST)/bin/gcmsc-umi
$(call host_obj,$(UMI_SRCS)): FLAGS_tools += $(TOML_CFLAGS)
$(eval $(call host_program,$(UMI_BIN),$(UMI_SRCS),simrun uplink_host))
HOST_BINS += $(UMI_BIN)

# make predict: each example sequence's predicted success probability under its documented
# default uncertainty (examples/<seq>.uncertainty.toml), PREDICT_SAMPLES samples each (default
# 200), on all cores; build/predict/<seq>/report.md and the summary build/predict/REPORT.md.
# Not in make test (minutes). quick.toml is left out: it spans two scenes without a world
# (it is the kinematic remote's sequence).
PREDICT_SAMPLES ?= 200
.PHONY: predict
predict: $(UMI_BIN)
	bash tools/umi/predict_examples.sh $(UMI_BIN) $(PREDICT_SAMPLES) $(O)/predict
