# drivers/uplink: the uplink's Linux port (UDP datagrams, libsodium MAC and key files), linked by
# the card, the host's remote sites and the stations.
$(eval $(call library,uplinkport,$(sort $(wildcard drivers/uplink/*.cpp)),core,-lsodium))
