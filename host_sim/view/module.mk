# host_sim/view/: the picture of a run (host_sim/view/README.md): MuJoCo's renderer over a copy of
# the plant's model, the overlays, the offscreen EGL back end (videos, tests), the GLFW window
# (gcmsc-sim --view), states.csv and gcmsc-render (the MP4 of a run from its states.csv).
$(eval $(call library,simview,$(filter-out host_sim/view/render_main.cpp,$(sort $(wildcard host_sim/view/*.cpp))),simrun simplant core,-lmujoco -lglfw -lEGL -lGL))
RENDER_BIN := $(HOST)/bin/gcmsc-render
$(eval $(call host_program,$(RENDER_BIN),host_sim/view/render_main.cpp,simview))
HOST_BINS += $(RENDER_BIN)
