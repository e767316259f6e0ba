# tools/campaign: gcmsc-soak (make soak) and gcmsc-faults (make faults), README.md.
SOAK_BIN := $(HOST)/bin/gcmsc-soak
FAULTS_BIN := $(HOST)/bin/gcmsc-faults
$(eval $(call host_program,$(SOAK_BIN),tools/campaign/soak.cpp tools/campaign/campaign.cpp,simrun))
HOST_BINS += $(SOAK_BIN)

SOAK_CYCLES ?= 10000000
.PHONY: soak
soak: deps-check $(SOAK_BIN)
	nice -n 19 $(SOAK_BIN) --cycles $(SOAK_CYCLES) --out $(O)/soak
$(eval $(call host_program,$(FAULTS_BIN),tools/campaign/faults.cpp tools/campaign/fault_plan.cpp tools/campaign/uplink_faults.cpp tools/campaign/campaign.cpp,simrun uplink_host))
HOST_BINS += $(FAULTS_BIN)

N ?= 1000
FAULTS_SEED ?= 1
FAULTS_JOBS ?= 2
.PHONY: faults
faults: deps-check $(FAULTS_BIN)
	nice -n 19 $(FAULTS_BIN) --runs $(N) --seed $(FAULTS_SEED) --jobs $(FAULTS_JOBS) --out $(O)/faults
