# drivers/ (drivers/README.md), in dependency order.
include drivers/devices/module.mk
include drivers/socketcan/module.mk
include drivers/uplink/module.mk
include drivers/emu/module.mk
