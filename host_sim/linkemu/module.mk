# host_sim/linkemu/: link emulation (delay, jitter, loss, duplication, reordering, corruption,
# outages) between a station and a remote site.
$(eval $(call library,linkemu,$(sort $(wildcard host_sim/linkemu/*.cpp)),,))
