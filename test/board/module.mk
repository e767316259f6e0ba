# test/board: the targets' shell tests, and the test equipment they need.

# Generators run on the host for the firmware self-test: the host's outputs of the firmware's
# scenario (gen/gen_expected.cpp) and the door task's inputs recorded from host_sim with the
# host's outputs (gen/record_door.cpp).
FW_EXPECT_GEN := $(HOST)/bin/gcmsc-fw-expected
$(eval $(call host_program,$(FW_EXPECT_GEN),test/board/gen/gen_expected.cpp,core))
$(CM7)/gen/fw_expected.inc: $(FW_EXPECT_GEN)
	@mkdir -p $(@D)
	@$(FW_EXPECT_GEN) >$@.tmp && mv $@.tmp $@
$(call cm7_obj,board/firmware/selftest_main.cpp): $(CM7)/gen/fw_expected.inc
FW_DOOR_GEN := $(HOST)/bin/gcmsc-fw-door-record
$(eval $(call host_program,$(FW_DOOR_GEN),test/board/gen/record_door.cpp,simrun))
$(CM7)/gen/door_recorded.inc: $(FW_DOOR_GEN) tasks/paper/door_open_auto.toml
	@mkdir -p $(@D)
	@$(FW_DOOR_GEN) tasks/paper/door_open_auto.toml >$@.tmp && mv $@.tmp $@
$(call cm7_obj,board/firmware/door_selftest.cpp): $(CM7)/gen/door_recorded.inc

# The device emulators in front of a rigid-body plant (test/board/emu), the second aarch64
# program in the emulated card's kernel (test/board/board_vcan_test.sh). No no-heap proof: it
# is not card code.
A64_EMU_BIN := $(A64)/bin/gcmsc-can-emu
$(eval $(call a64_program,$(A64_EMU_BIN),$(sort $(wildcard test/board/emu/*.cpp)) board/linux/can_arm.cpp,executive devemu socketcan))
# A minimal uplink station beside the card for board_vcan_test.sh's uplink run (gcmsc-umi
# cannot run in the emulated card).
A64_STATION_BIN := $(A64)/bin/gcmsc-uplink-station
$(eval $(call a64_program,$(A64_STATION_BIN),test/board/station/uplink_station.cpp,executive uplinkport,$(A64_SODIUM_LIB)))
test: $(A64_EMU_BIN) $(A64_STATION_BIN) $(A64_TESTS)
