# host_sim/uplink/: the uplink's host ports: libsodium MAC (mk/deps-link.txt) and UDP sockets.
UPLINK_HOST_SRCS := $(sort $(wildcard host_sim/uplink/*.cpp))
UPLINK_HOST_LIB := $(HOST)/lib/libgcmsc_uplink_host.a
SODIUM_LIBS := -lsodium
$(eval $(call host_lib,$(UPLINK_HOST_LIB),$(UPLINK_HOST_SRCS)))
# gcmsc-uplink-remote: the stand-in remote site over UDP (kinematic plant, real core).
UPLINK_REMOTE_BIN := $(HOST)/bin/gcmsc-uplink-remote
$(eval $(call host_prog,$(UPLINK_REMOTE_BIN),host_sim/uplink/remote/main.cpp,$(UPLINK_HOST_LIB) $(HOST)/lib/libgcmsc_linkemu.a $(CORE_LIB) $(HOSTPORT_LIB),$(SODIUM_LIBS)))
HOST_BINS += $(UPLINK_REMOTE_BIN)
