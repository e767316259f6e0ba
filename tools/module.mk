# tools/: each tool folder has its own module.mk (tools/README.md).
include $(sort $(wildcard tools/*/module.mk))
