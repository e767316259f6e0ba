# Firmware: bare-metal Cortex-M7 with the double-precision FPU (Debian 12 gcc-arm-none-eabi 12,
# newlib nano). Board: Arm MPS2 with the AN500 FPGA image (qemu-system-arm -M mps2-an500).
CM7 := $(CROSS_O)/cortex-m7
CM7_CXX ?= arm-none-eabi-g++
CM7_CC ?= arm-none-eabi-gcc
CM7_NM ?= arm-none-eabi-nm
CM7_SIZE ?= arm-none-eabi-size
CM7_ARCH := -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb
CM7_OPT ?= -O2 -g
# -fno-ivopts: arm-none-eabi-g++ 12.2.1 (Debian 15:12.2.rel1-1) at -O1/-O2 miscompiles
# core/arm/dynamics.hpp's dynamics_detail::linkFrames: after ivopts rewrites the store address of
# f.rot[k] as integer arithmetic on the LinkFrames pointer, the call is deleted as if it had no
# effect (a noinline wrapper around it compiles to a bare `bx lr`), so inertiaMatrix and
# inverseDynamics read an unwritten LinkFrames (zeros or stack garbage; gravityTorques, which
# does not use linkFrames, was right). servoGainsForBandwidth then gave inf/garbage gains and the
# door self-test's servo torques came out NaN. -fno-ivopts (or -fno-tree-ch) removes it; the
# self-test's door stage gates the servo torques, so a recurrence fails test/board/firmware_test.sh.
CM7_CXXFLAGS := $(HOST_CXXSTD) $(CM7_ARCH) $(CM7_OPT) -fno-ivopts -ffp-contract=off -ffunction-sections \
                -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics \
                -fno-use-cxa-atexit -fstack-usage -I. $(EIGEN_INC) -MMD -MP
CM7_LDSCRIPT := board/firmware/mps2_an500.ld
# Own start-up (board/firmware/startup.cpp); newlib nano only for memcpy/memset and libm.
CM7_LDFLAGS := $(CM7_ARCH) -nostartfiles --specs=nano.specs -T$(CM7_LDSCRIPT) -Wl,--gc-sections
CM7_LDLIBS := -Wl,--start-group -lm -lc_nano -lgcc -Wl,--end-group
QEMU_ARM ?= qemu-system-arm
