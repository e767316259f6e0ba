BUSLOAD_BIN := $(HOST)/bin/gcmsc-busload
$(eval $(call host_program,$(BUSLOAD_BIN),tools/busload/main.cpp,cansim))
HOST_BINS += $(BUSLOAD_BIN)
