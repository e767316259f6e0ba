# drivers/emu: the CAN device emulators (the far end of the bus: host_sim, the firmware's
# self-test, the card's test equipment).
$(eval $(call library,devemu,$(sort $(wildcard drivers/emu/*.cpp)),candrv core,))
