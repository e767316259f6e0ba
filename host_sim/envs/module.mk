# host_sim/envs/: the paper's task environments (MuJoCo scenes and their force laws).
$(eval $(call library,simenvs,$(sort $(wildcard host_sim/envs/*.cpp)),simplant core,))
