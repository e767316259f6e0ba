# test/core/<sub>/*_test.cpp -> $(HOST)/test/core_<sub>_tests, one GoogleTest binary per
# subfolder, so that one suite's compile error does not hide the others' results. A suite links
# core and TEST_DEPS_<sub> (more libraries).
CORE_TEST_SUBDIRS := $(sort $(patsubst test/core/%/,%,$(dir $(wildcard test/core/*/*_test.cpp))))
# uplink: the wire, link and remote-site tests run over the uplink's MAC port and the link
# emulator.
TEST_DEPS_uplink := uplinkport linkemu
define core_test_suite
$(eval $(call host_program,$(HOST)/test/core_$(1)_tests,$(wildcard test/core/$(1)/*.cpp),core $(TEST_DEPS_$(1)),$(KDL_LIBS) $(GTEST_LIBS)))
TEST_BINS += $(HOST)/test/core_$(1)_tests
endef
# Under SAN=1 without noheap: its counting allocator replaces malloc and operator new in the
# program, which AddressSanitizer's own allocator must own (the plain build runs it).
$(foreach s,$(filter-out $(if $(filter 1,$(SAN)),noheap),$(CORE_TEST_SUBDIRS)),$(eval $(call core_test_suite,$(s))))

# The same suites cross-built for the card (run under qemu-aarch64 by test/board/aarch64_test.sh),
# without the files that need the host: the KDL oracle (no aarch64 KDL here) and the counting
# allocator (it relies on glibc's dynamic __libc_malloc; no-heap on aarch64 is proven by the
# link-time wrap and nm checks instead). oracle keeps the RTB reference values for gravity,
# inverse dynamics and M(q), so a miscompiled dynamics would fail on the card too.
A64_CORE_SUITES := geometry arm ik oracle gcmsc
HOST_ONLY_TESTS := test/core/oracle/gcmsc_kin_test.cpp test/core/oracle/kdl_oracle_test.cpp \
  test/core/oracle/iiwa14_urdf_test.cpp \
  test/core/gcmsc/no_alloc_test.cpp
$(foreach s,$(A64_CORE_SUITES),$(eval $(call a64_test,$(A64)/test/core_$(s)_tests,$(filter-out $(HOST_ONLY_TESTS),$(wildcard test/core/$(s)/*_test.cpp)),core)))

# libFuzzer target of the uplink message decoder (clang++; mk/deps-link.txt), built from sources
# so that the sanitizers see the whole decoder. A brief run is in make test
# (test/core/uplink/fuzz_brief_test.sh); make fuzz-uplink [UPLINK_FUZZ_TIME=600] runs long.
UPLINK_FUZZ := $(HOST)/fuzz/uplink_fuzz
UPLINK_FUZZ_SRCS := test/core/uplink/fuzz/uplink_fuzz.cpp $(sort $(wildcard core/uplink/*.cpp)) \
  core/gcmsc/validate.cpp core/gcmsc/monitors.cpp core/geometry/geometry.cpp \
  drivers/uplink/sodium_mac.cpp \
  host_sim/port/assert_host.cpp
$(UPLINK_FUZZ): $(UPLINK_FUZZ_SRCS) $(wildcard core/uplink/*.hpp) core/gcmsc/params.hpp
	@mkdir -p $(@D)
	@echo "FUZZ $@"
	@$(FUZZ_CXX) -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
	  -I. $(EIGEN_INC) -o $@ $(UPLINK_FUZZ_SRCS) -lsodium
HOST_BINS += $(UPLINK_FUZZ)
UPLINK_FUZZ_TIME ?= $(FUZZ_TIME)
.PHONY: fuzz-uplink
FUZZ_NAMES += uplink
fuzz-uplink: $(UPLINK_FUZZ)
	@mkdir -p $(O)/fuzz/uplink-corpus
	nice -n 19 $(UPLINK_FUZZ) $(call fuzz_limit,$(UPLINK_FUZZ_TIME)) -print_final_stats=1 \
	  -artifact_prefix=$(O)/fuzz/uplink- $(O)/fuzz/uplink-corpus test/fuzz/seeds/uplink
