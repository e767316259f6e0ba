# host_sim/can: the simulated CAN bus with frame timing, the bus schedule, the CAN rig (drivers
# and emulators on one simulated bus) and the candump logger.
$(eval $(call library,cansim,$(sort $(wildcard host_sim/can/*.cpp)),devemu candrv core,))
