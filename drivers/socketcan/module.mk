# drivers/socketcan: the Linux SocketCAN adapter (only Linux programs link it).
$(eval $(call library,socketcan,drivers/socketcan/socketcan_bus.cpp,candrv,))
