# executive/: the cyclic executive, target-independent; the same sources are built for the host,
# the aarch64 card and the Cortex-M7 firmware.
$(eval $(call library,executive,$(sort $(wildcard executive/*.cpp)),candrv core,))
