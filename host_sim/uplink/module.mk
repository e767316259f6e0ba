# host_sim/uplink/: the remote site's host transport and the host tools' text for the uplink's
# Linux port (drivers/uplink).
$(eval $(call library,uplink_host,$(sort $(wildcard host_sim/uplink/*.cpp)),linkemu uplinkport core,))
# gcmsc-uplink-remote: the stand-in remote site over UDP (kinematic plant, real core).
UPLINK_REMOTE_BIN := $(HOST)/bin/gcmsc-uplink-remote
$(eval $(call host_program,$(UPLINK_REMOTE_BIN),host_sim/uplink/remote/main.cpp,uplink_host))
HOST_BINS += $(UPLINK_REMOTE_BIN)
