# Cross targets (issue 6): the aarch64 arm controller card and the Cortex-M7 firmware.
#   make cross     static aarch64 core + executive + unit tests (+ board binary when present)
#   make firmware  the Cortex-M7 self-test image for qemu mps2-an500
#   make wcet      instruction counts and stack per task (tools/wcet)
# `make test` builds both and runs them under qemu through the shell tests in test/board/.
include mk/toolchain-aarch64.mk
include mk/toolchain-cortexm7.mk

cross_comma := ,
cross_empty :=
cross_space := $(cross_empty) $(cross_empty)
# Any use of these fails the link (the __wrap_ symbols are never defined), and board/check_noheap.sh
# fails the build when nm finds them in an ELF.
NOHEAP_C_SYMS := malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
NOHEAP_EXC_SYMS := __cxa_throw __cxa_allocate_exception
NOHEAP_NEW_SYMS_A64 := _Znwm _Znam _ZnwmRKSt9nothrow_t _ZnamRKSt9nothrow_t _ZdlPv _ZdaPv _ZdlPvm _ZdaPvm
NOHEAP_NEW_SYMS_CM7 := _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj
cross_wrap = -Wl,$(subst $(cross_space),$(cross_comma),$(addprefix --wrap=,$(1)))
NOHEAP_CHECK := bash board/check_noheap.sh

# Tests shell scripts find the build root and the symbol lists here (they also run stand-alone
# with build/ and their own copy of the lists).
export GCMSC_BUILD := $(O)
export NOHEAP_C_SYMS NOHEAP_EXC_SYMS NOHEAP_NEW_SYMS_A64 NOHEAP_NEW_SYMS_CM7

# ---------------------------------------------------------------- aarch64 (arm controller card)
a64_obj = $(patsubst %.cpp,$(A64)/obj/%.o,$(1))
$(A64)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "A64  $<"
	@$(A64_CXX) $(A64_CXXFLAGS) $(FLAGS_$(call topdir,$<)) -c $< -o $@

A64_CORE_LIB := $(A64)/lib/libgcmsc_core.a
A64_EXEC_LIB := $(A64)/lib/libgcmsc_executive.a
A64_PORT_SRCS := $(sort $(wildcard board/linux/port/*.cpp))
A64_PORT_LIB := $(A64)/lib/libgcmsc_linuxport.a
# The CAN drivers (portable layer + the SocketCAN adapter) for the card.
A64_CANDRV_SRCS := $(CANDRV_SRCS) $(SOCKETCAN_SRCS)
A64_CANDRV_LIB := $(A64)/lib/libgcmsc_candrv.a
$(A64_CORE_LIB): $(call a64_obj,$(CORE_SRCS))
$(A64_EXEC_LIB): $(call a64_obj,$(EXEC_SRCS))
$(A64_PORT_LIB): $(call a64_obj,$(A64_PORT_SRCS))
$(A64_CANDRV_LIB): $(call a64_obj,$(A64_CANDRV_SRCS))
$(A64_CORE_LIB) $(A64_EXEC_LIB) $(A64_PORT_LIB) $(A64_CANDRV_LIB):
	@mkdir -p $(@D)
	@echo "AR   $@"
	@rm -f $@ && $(A64_AR) rcs $@ $^

# GoogleTest for aarch64, built from the sources Debian ships with libgtest-dev.
GTEST_SRC ?= /usr/src/googletest/googletest
A64_GTEST_LIB := $(A64)/lib/libgtest_all.a
$(A64)/gtest/%.o: $(GTEST_SRC)/src/%.cc
	@mkdir -p $(@D)
	@echo "A64  $<"
	@$(A64_CXX) -std=c++17 -O1 -isystem $(GTEST_SRC)/include -I$(GTEST_SRC) -c $< -o $@
$(A64_GTEST_LIB): $(A64)/gtest/gtest-all.o $(A64)/gtest/gtest_main.o
	@mkdir -p $(@D)
	@rm -f $@ && $(A64_AR) rcs $@ $^

# Cross-built core suites: the test/core/<sub> folders below, minus files that need the host's KDL
# oracle (no aarch64 KDL here) and files that replace malloc (the counting allocator relies on
# glibc's dynamic __libc_malloc; the static aarch64 link has its own, and no-heap on aarch64 is
# proven by the link-time wrap and nm checks instead). oracle keeps the RTB reference values for
# gravity, inverse dynamics and M(q), so a miscompiled dynamics (as arm-none-eabi-g++ 12.2 did at
# -O2, see board/README.md) would fail here too.
A64_CORE_SUITES ?= geometry arm ik oracle gcmsc
a64_suite_srcs = $(shell grep -L -E 'kdl|<(chain|frames)\.hpp>|extern "C" void\* malloc' $(wildcard test/core/$(1)/*_test.cpp) /dev/null 2>/dev/null | grep -v /dev/null)
A64_TESTS :=
define a64_test_prog
$(1): $(call a64_obj,$(2)) $(3) $(A64_GTEST_LIB)
	@mkdir -p $$(@D)
	@echo "LD   $$@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $$@ $(call a64_obj,$(2)) $(3) $(A64_GTEST_LIB) -pthread
A64_TESTS += $(1)
endef
$(foreach s,$(A64_CORE_SUITES),$(eval $(call a64_test_prog,$(A64)/test/core_$(s)_tests,$(call a64_suite_srcs,$(s)),$(A64_CORE_LIB) $(A64_PORT_LIB))))
$(eval $(call a64_test_prog,$(A64)/test/board_tests,$(BOARD_TEST_SRCS),$(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)))
# FLAGS for the gtest include path on the cross build of tests.
$(A64)/obj/test/%.o: A64_CXXFLAGS += -isystem $(GTEST_SRC)/include

# The no-heap proof for the card: glibc's own start-up uses malloc, so the C allocator check is
# made on a relocatable link of every project object in the binary; operator new/delete and the
# exception allocator are wrapped and checked on the final static ELF as well.
A64_BOARD_SRCS := $(sort $(wildcard board/linux/*.cpp))
A64_BOARD_BIN := $(A64)/bin/gcmsc-board
# The uplink's MAC on the card (board/linux/uplink.cpp): libsodium, Debian libsodium-dev:arm64.
A64_SODIUM_LIB := /usr/lib/aarch64-linux-gnu/libsodium.a
ifneq ($(A64_BOARD_SRCS),)
$(A64)/noheap/board-objs.o: $(call a64_obj,$(A64_BOARD_SRCS)) $(A64_EXEC_LIB) $(A64_CANDRV_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
	@mkdir -p $(@D)
	@aarch64-linux-gnu-ld -r -o $@ $(call a64_obj,$(A64_BOARD_SRCS)) --whole-archive $(A64_EXEC_LIB) $(A64_PORT_LIB) $(A64_CANDRV_LIB) --no-whole-archive $(A64_CORE_LIB)
	@$(NOHEAP_CHECK) --nm $(A64_NM) $@ $(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)
$(A64_BOARD_BIN): $(call a64_obj,$(A64_BOARD_SRCS)) $(A64_EXEC_LIB) $(A64_CANDRV_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB) $(A64)/noheap/board-objs.o
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(A64_CXX) $(A64_LDFLAGS) $(call cross_wrap,$(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)) -o $@ \
	  $(call a64_obj,$(A64_BOARD_SRCS)) $(A64_EXEC_LIB) $(A64_CANDRV_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB) $(A64_SODIUM_LIB)
	@$(NOHEAP_CHECK) --nm $(A64_NM) $@ $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_A64)
CROSS_OUT += $(A64_BOARD_BIN)
endif

# A minimal uplink station (board/linux/station/), test equipment beside the card for
# test/board/board_vcan_test.sh's uplink run (gcmsc-umi cannot run in the emulated card).
A64_STATION_SRCS := board/linux/station/uplink_station.cpp board/linux/uplink.cpp
A64_STATION_BIN := $(A64)/bin/gcmsc-uplink-station
$(A64_STATION_BIN): $(call a64_obj,$(A64_STATION_SRCS)) $(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $@ $(call a64_obj,$(A64_STATION_SRCS)) $(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB) $(A64_SODIUM_LIB)
CROSS_OUT += $(A64_STATION_BIN)

# The device emulators in front of a rigid-body plant (board/linux/emu/), the second aarch64
# program in the emulated card's kernel (test/board/board_vcan_test.sh). Test equipment, not
# card code: no no-heap proof.
A64_EMU_SRCS := $(sort $(wildcard board/linux/emu/*.cpp)) board/linux/can_arm.cpp host_sim/can/devices.cpp
A64_EMU_BIN := $(A64)/bin/gcmsc-can-emu
$(A64_EMU_BIN): $(call a64_obj,$(A64_EMU_SRCS)) $(A64_CANDRV_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $@ $(call a64_obj,$(A64_EMU_SRCS)) $(A64_CANDRV_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
CROSS_OUT += $(A64_EMU_BIN)

.PHONY: cross
cross: $(A64_TESTS) $(CROSS_OUT)

# ---------------------------------------------------------------- Cortex-M7 firmware
cm7_obj = $(patsubst %.cpp,$(CM7)/obj/%.o,$(1))
# The toolchain file holds the compiler flags (e.g. the -fno-ivopts workaround): a change to it
# must rebuild every firmware object.
$(CM7)/obj/%.o: %.cpp mk/toolchain-cortexm7.mk
	@mkdir -p $(@D)
	@echo "CM7  $<"
	@$(CM7_CXX) $(CM7_CXXFLAGS) $(FLAGS_$(call topdir,$<)) -I$(CM7)/gen -c $< -o $@

FW_SRCS := $(sort $(wildcard board/firmware/*.cpp))
FW_ELF := $(CM7)/bin/gcmsc-fw-selftest.elf
FW_CORE_SRCS := $(CORE_SRCS)
# Expected values computed on the host by the host build of core.
FW_EXPECT_GEN := $(HOST)/bin/gcmsc-fw-expected
$(eval $(call host_prog,$(FW_EXPECT_GEN),board/firmware/gen/gen_expected.cpp,$(CORE_LIB) $(HOSTPORT_LIB),))
$(CM7)/gen/fw_expected.inc: $(FW_EXPECT_GEN)
	@mkdir -p $(@D)
	@$(FW_EXPECT_GEN) >$@.tmp && mv $@.tmp $@
$(call cm7_obj,board/firmware/selftest_main.cpp): $(CM7)/gen/fw_expected.inc
# Part 4: the door task's inputs recorded from host_sim (MuJoCo) and the host's outputs.
FW_DOOR_GEN := $(HOST)/bin/gcmsc-fw-door-record
$(eval $(call host_prog,$(FW_DOOR_GEN),board/firmware/gen/record_door.cpp,$(SIMRUN_LIB) $(HOST)/lib/libgcmsc_executive.a $(SIM_TASKFILE_LIB) $(HOST)/lib/libgcmsc_simenvs.a $(HOST)/lib/libgcmsc_simplant.a $(SIM_CAN_LIBS) $(CORE_LIB) $(HOSTPORT_LIB),-lmujoco -ltomlplusplus))
$(CM7)/gen/door_recorded.inc: $(FW_DOOR_GEN) tasks/paper/door_open_auto.toml
	@mkdir -p $(@D)
	@$(FW_DOOR_GEN) tasks/paper/door_open_auto.toml >$@.tmp && mv $@.tmp $@
$(call cm7_obj,board/firmware/door_selftest.cpp): $(CM7)/gen/door_recorded.inc

# The CAN drivers (portable layer) talk through the firmware's loopback CAN port; host_sim's
# device emulators are the loopback's far end in the self-test (test equipment).
FW_CAN_SRCS := $(CANDRV_SRCS) host_sim/can/devices.cpp
# ... compiled with core's real-time flags on the firmware (no Eigen heap path may link).
$(call cm7_obj,host_sim/can/devices.cpp): FLAGS_host_sim += $(CORE_RT)
FW_OBJS := $(call cm7_obj,$(FW_SRCS) $(EXEC_SRCS) $(FW_CORE_SRCS) $(FW_CAN_SRCS))
$(FW_ELF): $(FW_OBJS) $(CM7_LDSCRIPT)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(CM7_CXX) $(CM7_LDFLAGS) $(call cross_wrap,$(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_CM7)) \
	  -Wl,-Map=$(@:.elf=.map) -o $@ $(FW_OBJS) $(CM7_LDLIBS)
	@$(NOHEAP_CHECK) --nm $(CM7_NM) $@ $(NOHEAP_C_SYMS) $(NOHEAP_EXC_SYMS) $(NOHEAP_NEW_SYMS_CM7)
	@$(CM7_SIZE) $@ | tail -1 | awk '{print "SIZE " $$0}'

.PHONY: firmware
firmware: $(FW_ELF)

# The shell tests in test/board/ need these.
test: cross firmware

# ---------------------------------------------------------------- WCET harness (tools/wcet)
# aarch64 instruction counts: gcmsc-wcet-a64 under qemu-aarch64 with the plugin.
WCET_A64_BIN := $(A64)/bin/gcmsc-wcet-a64
WCET_A64_SRCS := tools/wcet/a64_wcet_main.cpp
$(A64)/gen/paper_params.inc: $(WCET_PARAMS_GEN) $(sort $(wildcard tasks/paper/*.toml))
	@mkdir -p $(@D)
	@$(WCET_PARAMS_GEN) $(sort $(wildcard tasks/paper/*.toml)) >$@.tmp && mv $@.tmp $@
$(call a64_obj,$(WCET_A64_SRCS)): A64_CXXFLAGS += -I$(A64)/gen
$(call a64_obj,$(WCET_A64_SRCS)): $(A64)/gen/paper_params.inc
$(WCET_A64_BIN): $(call a64_obj,$(WCET_A64_SRCS)) $(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $@ $^

# The uplink's remote site per stage and per call in aarch64 instructions
# (test/uplink/uplink_a64_insn_test.sh): core's RemoteSite with the card's MAC.
UPLINK_A64_BIN := $(A64)/bin/gcmsc-uplink-a64
UPLINK_A64_SRCS := tools/wcet/uplink_a64.cpp board/linux/uplink.cpp
$(UPLINK_A64_BIN): $(call a64_obj,$(UPLINK_A64_SRCS)) $(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB)
	@mkdir -p $(@D)
	@echo "LD   $@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $@ $(call a64_obj,$(UPLINK_A64_SRCS)) $(A64_EXEC_LIB) $(A64_CORE_LIB) $(A64_PORT_LIB) $(A64_SODIUM_LIB)
# test/uplink/uplink_a64_insn_test.sh (make test) runs it.
test: $(UPLINK_A64_BIN)

.PHONY: wcet
wcet: $(FW_ELF) $(WCET_HOST_BIN) $(WCET_A64_BIN) $(WCET_PLUGIN)
	@bash tools/wcet/wcet.sh $(O)
# wcet_test.sh (make test) runs tools/wcet/wcet.sh: it needs the wcet programs too.
test: $(WCET_HOST_BIN) $(WCET_A64_BIN) $(WCET_PLUGIN)
