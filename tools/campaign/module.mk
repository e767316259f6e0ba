# tools/campaign: gcmsc-soak (make soak) and gcmsc-faults (make faults), README.md.
SOAK_BIN := $(HOST)/bin/gcmsc-soak
FAULTS_BIN := $(HOST)/bin/gcmsc-faults
$(eval $(call host_program,$(SOAK_BIN),tools/campaign/soak.cpp tools/campaign/campaign.cpp,simrun))
HOST_BINS += $(SOAK_BIN)

SOAK_CYCLES ?= 10000000
.PHONY: soak
soak: deps-check $(SOAK_BIN)
	$(SOAK_BIN) --cycles $(SOAK_CYCLES) --out $(O)/soak
