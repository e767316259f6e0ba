# drivers/can + drivers/devices: the portable CAN layer (no OS headers), one library.
$(eval $(call library,candrv,$(sort $(wildcard drivers/can/*.cpp drivers/devices/*.cpp)),core,))
