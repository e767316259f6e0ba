# libFuzzer targets (clang++, mk/deps-can.txt): each program is linked from the sources of every
# library it needs, compiled again under $(HOST)/fuzz/obj with libFuzzer's coverage and
# AddressSanitizer and UndefinedBehaviorSanitizer (-fno-sanitize-recover=all), so the fuzzer and
# the sanitizers see the whole reader. The parts' own warning flags are checked by the GCC
# build; here only the fuzz harnesses (test/) keep -Werror.
#
#   $(eval $(call fuzz_program,NAME,SRCS,DEPS,LDLIBS,SEEDS))
# builds $(HOST)/fuzz/NAME and $(HOST)/fuzz/NAME-seed/ (a copy of SEEDS, files of the tree, with
# test/fuzz/regressions/NAME/, the inputs that once failed). `make fuzz-NAME` runs it for
# FUZZ_TIME seconds (niced) on $(O)/fuzz/NAME-corpus seeded from both, or FUZZ_RUNS executions
# when that is set; `make fuzz` runs every target one after the other;
# test/fuzz/fuzz_brief_test.sh (make test) runs each briefly.
FUZZ_CXX ?= $(CCACHE) clang++
FUZZ_TIME ?= 600
FUZZ_RUNS ?=
# libFuzzer's limit of a long run: FUZZ_RUNS executions if set, else $(1) seconds.
fuzz_limit = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(1))
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_CXXFLAGS := -std=c++17 -g -O1 -I. $(EIGEN_INC) -MMD -MP -DTOML_HEADER_ONLY=0 \
  -DTOML_SHARED_LIB=1 $(FUZZ_SAN) -fsanitize=fuzzer-no-link
# GCC-only warnings clang does not know, and what only the GCC build needs.
FUZZ_DROP := -Werror -Wduplicated-cond -Wlogical-op -fstack-usage
fuzz_flags = $(if $(filter test,$(1)),$(filter-out -Wduplicated-cond -Wlogical-op,$(FLAGS_test)) \
  -DGCMSC_SOURCE_DIR=\"$(CURDIR)\",\
  $(filter-out $(FUZZ_DROP),$(FLAGS_$(1))) -w)
fuzz_obj = $(patsubst %.cpp,$(HOST)/fuzz/obj/%.o,$(1))
FUZZ_NAMES :=

$(HOST)/fuzz/obj/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "FCXX $<"
	@$(FUZZ_CXX) $(FUZZ_CXXFLAGS) $(call fuzz_flags,$(call topdir,$<)) -c $< -o $@

# $(call fuzz_program,NAME,SRCS,DEPS,LDLIBS,SEEDS)
define fuzz_program
$(call check_declared,$(1),$(3))
$(HOST)/fuzz/$(1): $(call fuzz_obj,$(2) $(foreach d,$(call dep_closure,$(3) hostport),$(SRCS_$(d))))
	@mkdir -p $$(@D)
	@echo "FUZZ $$@"
	@$(FUZZ_CXX) $(FUZZ_SAN) -fsanitize=fuzzer -o $$@ $$^ $(call ldlibs_of,$(3)) $(4)
$(HOST)/fuzz/$(1)-seed/.stamp: $(5) $(wildcard test/fuzz/regressions/$(1)/*)
	@rm -rf $$(@D) && mkdir -p $$(@D)
	@i=0; for f in $(5) $(wildcard test/fuzz/regressions/$(1)/*); do \
	  i=$$$$((i + 1)); cp "$$$$f" "$$(@D)/$$$$i-$$$$(basename "$$$$f")"; done; touch $$@
HOST_BINS += $(HOST)/fuzz/$(1) $(HOST)/fuzz/$(1)-seed/.stamp
FUZZ_NAMES += $(1)
.PHONY: fuzz-$(1)
fuzz-$(1): $(HOST)/fuzz/$(1) $(HOST)/fuzz/$(1)-seed/.stamp
	@mkdir -p $(O)/fuzz/$(1)-corpus
	nice -n 19 $(HOST)/fuzz/$(1) $$(call fuzz_limit,$(FUZZ_TIME)) -print_final_stats=1 \
	  -artifact_prefix=$(O)/fuzz/$(1)- $(O)/fuzz/$(1)-corpus $(HOST)/fuzz/$(1)-seed
endef

# Every target, one after the other (each may use a core; two would compete with the build).
.PHONY: fuzz
fuzz:
	@$(MAKE) --no-print-directory -j1 $(addprefix fuzz-,$(FUZZ_NAMES))
