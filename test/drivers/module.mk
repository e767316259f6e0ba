# test/drivers: drivers_tests (the codecs against docs/can/gcmsc.dbc; the uplink's UDP and MAC
# port on 127.0.0.1, test/drivers/uplink), the SocketCAN test under a real kernel
# (test/drivers/qemu) and the CAN decoders' libFuzzer target.
DRIVERS_TEST_SRCS := $(sort $(wildcard test/drivers/*_test.cpp test/drivers/uplink/*_test.cpp))
DRIVERS_TEST_BIN := $(HOST)/test/drivers_tests
$(call host_obj,$(DRIVERS_TEST_SRCS)): FLAGS_test += -DGCMSC_SOURCE_DIR='"$(CURDIR)"'
# linkemu: the loopback test sends the station's uplink through the link emulator.
$(eval $(call host_program,$(DRIVERS_TEST_BIN),$(DRIVERS_TEST_SRCS),candrv uplinkport linkemu,$(GTEST_LIBS)))
TEST_BINS += $(DRIVERS_TEST_BIN)

# The static SocketCAN test program for the qemu guest (test/drivers/qemu/socketcan_qemu_test.sh).
# Not under SAN=1: AddressSanitizer cannot link a static program, and the guest has no shared
# libraries (test/module.mk leaves its test out there).
CAN_GUEST_BIN := $(HOST)/test/gcmsc-socketcan-guest
ifneq ($(SAN),1)
$(eval $(call host_program,$(CAN_GUEST_BIN),test/drivers/qemu/guest_socketcan.cpp,socketcan cansim,-static -pthread))
HOST_BINS += $(CAN_GUEST_BIN)
endif

# libFuzzer target for every CAN decoder (clang++, mk/deps-can.txt), built from sources so the
# sanitizers see the whole decoder. Brief run: test/drivers/can_fuzz_brief_test.sh (make test);
# long run: make fuzz-can [CAN_FUZZ_TIME=600] (also part of make fuzz).
CAN_FUZZ_CXX ?= clang++
CAN_FUZZ := $(HOST)/fuzz/can_fuzz
CAN_FUZZ_SRCS := test/drivers/fuzz/can_fuzz.cpp $(sort $(wildcard drivers/devices/*.cpp)) \
  host_sim/can/candump_log.cpp host_sim/can/sim_bus.cpp host_sim/port/assert_host.cpp
$(CAN_FUZZ): $(CAN_FUZZ_SRCS) $(wildcard drivers/*/*.hpp) host_sim/can/candump_log.hpp host_sim/can/sim_bus.hpp
	@mkdir -p $(@D)
	@echo "FUZZ $@"
	@$(CAN_FUZZ_CXX) -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	  -I. $(EIGEN_INC) -o $@ $(CAN_FUZZ_SRCS)
HOST_BINS += $(CAN_FUZZ)
CAN_FUZZ_TIME ?= $(FUZZ_TIME)
.PHONY: fuzz-can
FUZZ_NAMES += can
fuzz-can: $(CAN_FUZZ)
	@mkdir -p $(O)/fuzz/can-corpus
	nice -n 19 $(CAN_FUZZ) $(call fuzz_limit,$(CAN_FUZZ_TIME)) -print_final_stats=1 \
	  -artifact_prefix=$(O)/fuzz/can- $(O)/fuzz/can-corpus test/fuzz/seeds/can
