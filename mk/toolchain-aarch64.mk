# The arm controller card: aarch64 Linux, static binaries (Debian 12 g++-aarch64-linux-gnu, GCC 12).
# Same language level and per-folder flags as the host (FLAGS_core etc. from toolchain-host.mk).
A64 := $(CROSS_O)/aarch64
A64_CXX ?= aarch64-linux-gnu-g++
A64_AR ?= aarch64-linux-gnu-ar
A64_NM ?= aarch64-linux-gnu-nm
A64_OPT ?= -O2 -g
# -ffp-contract=off: no fused multiply-add, so results stay within a few ULP of the host's.
A64_CXXFLAGS := $(HOST_CXXSTD) $(A64_OPT) -ffp-contract=off -I. $(EIGEN_INC) -MMD -MP
A64_LDFLAGS := -static
QEMU_AARCH64 ?= qemu-aarch64
