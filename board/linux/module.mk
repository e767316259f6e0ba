# board/linux: the aarch64 arm controller card (gcmsc-board). `make cross` builds it and every
# aarch64 archive; the cross-built test suites are declared beside their host suites in test/.

# The card's ports (assert hook, emergency stop): aarch64 only, linked last in every aarch64
# program (core calls its assert hook).
SRCS_linuxport := $(sort $(wildcard board/linux/port/*.cpp))
DEPS_linuxport :=
$(foreach l,core candrv socketcan uplinkport devemu executive linuxport,$(eval $(call a64_library,$(l))))

# The uplink's MAC on the card (drivers/uplink): libsodium, Debian libsodium-dev:arm64, linked
# statically by every aarch64 program that links uplinkport.
A64_SODIUM_LIB := /usr/lib/aarch64-linux-gnu/libsodium.a

# The no-heap proof for the card: glibc's own start-up uses malloc, so the C allocator check is
# made on a relocatable link of every project object in the binary; operator new/delete and the
# exception allocator are wrapped and checked on the final static ELF as well.
A64_BOARD_SRCS := $(sort $(wildcard board/linux/*.cpp))
A64_BOARD_DEPS := executive socketcan uplinkport
A64_BOARD_BIN := $(A64)/bin/gcmsc-board
$(A64)/noheap/board-objs.o: $(call a64_obj,$(A64_BOARD_SRCS)) $(call a64_archives,$(A64_BOARD_DEPS))
	@mkdir -p $(@D)
	@aarch64-linux-gnu-ld -r -o $@ $(call a64_obj,$(A64_BOARD_SRCS)) --whole-archive \
	  $(filter-out $(call a64_archive,core),$(call a64_archives,$(A64_BOARD_DEPS))) --no-whole-archive \
	  $(call a64_archive,core)
	@$(NOHEAP_CHECK) --nm $(A64_NM) $@ $(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)
$(eval $(call a64_program,$(A64_BOARD_BIN),$(A64_BOARD_SRCS),$(A64_BOARD_DEPS),$(A64_SODIUM_LIB) \
  $(call cross_wrap,$(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)),\
  $(NOHEAP_CHECK) --nm $(A64_NM) $$@ $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)))
$(A64_BOARD_BIN): $(A64)/noheap/board-objs.o
CROSS_OUT += $(A64_BOARD_BIN)

.PHONY: cross
cross: $(CROSS_OUT)
test: cross
