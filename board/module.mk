# board/: the targets (board/README.md): the aarch64 card and the Cortex-M7 firmware.
include board/linux/module.mk
include board/firmware/module.mk
