# host_sim/ (host_sim/README.md), in dependency order.
$(eval $(call library,hostport,$(sort $(wildcard host_sim/port/*.cpp)),,))
include host_sim/plant/module.mk
include host_sim/envs/module.mk
include host_sim/can/module.mk
include host_sim/taskfile/module.mk
include host_sim/linkemu/module.mk
include host_sim/uplink/module.mk
include host_sim/sim/module.mk
