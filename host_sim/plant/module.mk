# host_sim/plant/: the MuJoCo adapter, the MJCF generated from core's arm model, and the device
# models (F/T sensor, encoders, amplifiers). MuJoCo's physics is reached only through
# mujoco_sim.cpp (host_sim/view draws with MuJoCo's renderer, never steps).
$(eval $(call library,simplant,$(sort $(wildcard host_sim/plant/*.cpp)),core,-lmujoco))
