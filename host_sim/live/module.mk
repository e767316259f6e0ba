# host_sim/live/: gcmsc-sim --live, the live operator (SDL2 input devices, the live loop); linked
# into gcmsc-sim (host_sim/sim/module.mk includes this file after the runner's library).
$(eval $(call library,simlive,$(sort $(wildcard host_sim/live/*.cpp)),simrun,-lSDL2))
