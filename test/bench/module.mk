# Google Benchmark suites (make bench). One binary: every test/bench/*.cpp is linked into it
# (arm_bench.cpp: gcmsc against Orocos KDL on the PUMA 560, and its main() with the
# FK + Jacobian + IK speed-up summary; other files only add BENCHMARK()s).
BENCH_ARM := $(HOST)/bench/gcmsc_arm_bench
$(eval $(call host_prog,$(BENCH_ARM),$(wildcard test/bench/*.cpp),$(CORE_LIB) $(HOSTPORT_LIB),$(KDL_LIBS) $(BENCH_LIBS)))
BENCH_BINS += $(BENCH_ARM)

# host_sim's speed (issue 4 item 8): the whole stack on the door tasks, and mj_step alone on the
# door scene with parts of the model removed (test/bench/plant/plant_bench.cpp). Run from the
# repository root.
BENCH_PLANT := $(HOST)/bench/gcmsc_plant_bench
$(eval $(call host_prog,$(BENCH_PLANT),test/bench/plant/plant_bench.cpp,$(HOST)/lib/libgcmsc_simrun.a $(HOST)/lib/libgcmsc_executive.a $(HOST)/lib/libgcmsc_taskfile.a $(HOST)/lib/libgcmsc_simenvs.a $(HOST)/lib/libgcmsc_simplant.a $(HOST)/lib/libgcmsc_cansim.a $(HOST)/lib/libgcmsc_candrv.a $(CORE_LIB) $(HOSTPORT_LIB),-lmujoco -ltomlplusplus $(BENCH_LIBS)))
BENCH_BINS += $(BENCH_PLANT)

# The uplink remote site's work per stage for one start command (test/bench/uplink/): MAC,
# decode, validate, Gcmsc::start, replies, RemoteSite per call (docs/uplink.md).
BENCH_UPLINK := $(HOST)/bench/gcmsc_uplink_bench
$(eval $(call host_prog,$(BENCH_UPLINK),test/bench/uplink/uplink_bench.cpp,$(TASKFILE_LIB) $(UPLINK_HOST_LIB) $(CORE_LIB) $(HOSTPORT_LIB),$(TOML_LIBS) $(SODIUM_LIBS) $(BENCH_LIBS)))
BENCH_BINS += $(BENCH_UPLINK)
