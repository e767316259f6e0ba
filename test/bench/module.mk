# Google Benchmark suites (make bench); make test builds them without running them.
# gcmsc_arm_bench: every test/bench/*.cpp (arm_bench.cpp: gcmsc against Orocos KDL on the PUMA
# 560, and its main() with the FK + Jacobian + IK speed-up summary; other files add BENCHMARK()s).
BENCH_ARM := $(HOST)/bench/gcmsc_arm_bench
$(eval $(call host_program,$(BENCH_ARM),$(wildcard test/bench/*.cpp),core,$(KDL_LIBS) $(BENCH_LIBS)))
BENCH_BINS += $(BENCH_ARM)
# gcmsc_plant_bench: the whole stack on the door tasks, and mj_step alone on the door scene with
# parts of the model removed. Run from the repository root.
BENCH_PLANT := $(HOST)/bench/gcmsc_plant_bench
$(eval $(call host_program,$(BENCH_PLANT),test/bench/plant/plant_bench.cpp,simrun,$(BENCH_LIBS)))
BENCH_BINS += $(BENCH_PLANT)
# gcmsc_uplink_bench: the remote site's work per stage for one start command (MAC, decode,
# validate, Gcmsc::start, replies, RemoteSite per call).
BENCH_UPLINK := $(HOST)/bench/gcmsc_uplink_bench
$(eval $(call host_program,$(BENCH_UPLINK),test/bench/uplink/uplink_bench.cpp,taskfile uplinkport,$(BENCH_LIBS)))
BENCH_BINS += $(BENCH_UPLINK)
# make bench-hostsim: host_sim's own instructions against mj_step's on door_open_auto, both paths,
# under callgrind (test/bench/plant/hostsim_cost.sh; report in $(O)/bench-hostsim/report.txt).
.PHONY: bench-hostsim
bench-hostsim: deps-check $(SIM_BIN)
	@nice -n 10 bash test/bench/plant/hostsim_cost.sh $(SIM_BIN) $(O)/bench-hostsim
