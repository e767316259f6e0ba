# host_sim/taskfile: task files (TOML, the paper's units) -> GcmscParams (SI). Uses Debian's
# shared toml++; TOML_CFLAGS is for every object that includes it.
TOML_CFLAGS := -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1
TASKFILE_SRCS := $(sort $(wildcard host_sim/taskfile/*.cpp))
$(call host_obj,$(TASKFILE_SRCS)): FLAGS_host_sim += $(TOML_CFLAGS)
$(eval $(call library,taskfile,$(TASKFILE_SRCS),core,-ltomlplusplus))
