# board/firmware: the Cortex-M7 self-test image for qemu mps2-an500 (`make firmware`). It links
# objects, not archives: the firmware's own sources, the executive and everything below it, and
# the CAN device emulators (the loopback bus's far end in the self-test). The recorded inputs and
# expected outputs it checks are generated on the host by test/board/gen (test/board/module.mk).
FW_SRCS := $(sort $(wildcard board/firmware/*.cpp))
FW_ELF := $(CM7)/bin/gcmsc-fw-selftest.elf
FW_OBJS := $(call cm7_obj,$(FW_SRCS) $(call srcs_of,executive devemu))
$(FW_ELF): $(FW_OBJS) $(CM7_LDSCRIPT)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(CM7_CXX) $(CM7_LDFLAGS) $(call cross_wrap,$(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_CM7)) \
	  -Wl,-Map=$(@:.elf=.map) -o $@ $(FW_OBJS) $(CM7_LDLIBS)
	@$(NOHEAP_CHECK) --nm $(CM7_NM) $@ $(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_CM7)
	@$(CM7_SIZE) $@ | tail -1 | awk '{print "SIZE " $$0}'

.PHONY: firmware
firmware: $(FW_ELF)
test: firmware
