# Rules for the cross targets: objects, archives and programs for the aarch64 card, objects for
# the Cortex-M7 firmware, and the no-heap proof's link-time wrap. What each target builds is
# declared by its own module.mk (board/linux, board/firmware, test/, tools/wcet).

# ---- no-heap proof (STYLE.md rule 7). Any use of these fails the link (the __wrap_ symbols are
# never defined), and mk/check_noheap.sh fails the build when nm finds them in an ELF. The lists
# are exported: the shell tests (test/board/noheap_test.sh, test/core/noheap/nm_core_test.sh)
# check these symbols and have no list of their own.
NOHEAP_C_SYMS := malloc free calloc realloc _malloc_r _free_r _calloc_r _realloc_r _sbrk _sbrk_r
NOHEAP_EXC_SYMS := __cxa_throw __cxa_allocate_exception
NOHEAP_NEW_SYMS_A64 := _Znwm _Znam _ZnwmRKSt9nothrow_t _ZnamRKSt9nothrow_t _ZdlPv _ZdaPv _ZdlPvm _ZdaPvm
NOHEAP_NEW_SYMS_CM7 := _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj
# Core's proof on the host library forbids these as well (not wrapped: the targets' C and C++
# runtimes use some of them): the other C allocators; rethrow, catch and unwinding (core is built
# without exceptions, so none may appear); the guards of thread-safe local statics (a lock, and
# possibly the heap). NOHEAP_CORE_PATTERNS: extended regular expressions over demangled names
# for every operator new/delete and libstdc++'s std::__throw_* helpers (what std::vector,
# std::array::at, std::string ... call to throw).
NOHEAP_CORE_SYMS := reallocarray aligned_alloc posix_memalign memalign valloc pvalloc strdup strndup \
  __cxa_rethrow __cxa_free_exception __cxa_begin_catch __cxa_end_catch _Unwind_Resume \
  __gxx_personality_v0 __cxa_guard_acquire __cxa_guard_release
NOHEAP_CORE_PATTERNS := ^operator.new ^operator.delete ^std::__throw_
cross_comma := ,
cross_empty :=
cross_space := $(cross_empty) $(cross_empty)
cross_wrap = -Wl,$(subst $(cross_space),$(cross_comma),$(addprefix --wrap=,$(1)))
NOHEAP_CHECK := bash mk/check_noheap.sh
export GCMSC_BUILD := $(O)
export NOHEAP_C_SYMS NOHEAP_EXC_SYMS NOHEAP_NEW_SYMS_A64 NOHEAP_NEW_SYMS_CM7 NOHEAP_CORE_SYMS
export NOHEAP_CORE_PATTERNS
# eval "$(make -s noheap-env)": the lists in a shell, to run the no-heap tests without make.
.PHONY: noheap-env
noheap-env:
	@$(foreach v,NOHEAP_C_SYMS NOHEAP_EXC_SYMS NOHEAP_NEW_SYMS_A64 NOHEAP_NEW_SYMS_CM7 \
	  NOHEAP_CORE_SYMS NOHEAP_CORE_PATTERNS,echo "export $(v)='$($(v))'";)

# ---- aarch64 (the arm controller card)
a64_obj = $(patsubst %.cpp,$(A64)/obj/%.o,$(1))
a64_archive = $(A64)/lib/libgcmsc_$(1).a
# The card's port library (board/linux/port) takes the host's place in every aarch64 program.
a64_archives = $(foreach d,$(call dep_closure,$(1) linuxport),$(call a64_archive,$(d)))
$(A64)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "A64  $<"
	@$(A64_CXX) $(A64_CXXFLAGS) $(FLAGS_$(call topdir,$<)) -c $< -o $@
# Tests cross-built for the card find GoogleTest's headers.
$(A64)/obj/test/%.o: A64_CXXFLAGS += -isystem $(GTEST_SRC)/include

# $(call a64_library,NAME): the aarch64 archive of a library declared with `library`.
define a64_library
$(call a64_archive,$(1)): $(call a64_obj,$(SRCS_$(1)))
	@mkdir -p $$(@D)
	@echo "AR   $$@"
	@rm -f $$@ && $(A64_AR) rcs $$@ $$^
endef

# $(call a64_program,OUT,SRCS,DEPS[,EXTRA_LINK[,CHECK]]): a static aarch64 program; CHECK is a
# command run on the linked program.
define a64_program
$(call check_declared,$(1),$(3))
$(1): $(call a64_obj,$(2)) $(call a64_archives,$(3))
	@mkdir -p $$(@D)
	@echo "LD   $$@"
	@$(A64_CXX) $(A64_LDFLAGS) -o $$@ $(call a64_obj,$(2)) $(call a64_archives,$(3)) $(4)
	$(if $(5),@$(5))
endef

# GoogleTest for aarch64, built from the sources Debian ships with libgtest-dev.
GTEST_SRC ?= /usr/src/googletest/googletest
A64_GTEST_LIB := $(A64)/lib/libgtest_all.a
$(A64)/gtest/%.o: $(GTEST_SRC)/src/%.cc
	@mkdir -p $(@D)
	@echo "A64  $<"
	@$(A64_CXX) -std=c++17 -O1 -isystem $(GTEST_SRC)/include -I$(GTEST_SRC) -c $< -o $@
$(A64_GTEST_LIB): $(A64)/gtest/gtest-all.o $(A64)/gtest/gtest_main.o
	@mkdir -p $(@D)
	@rm -f $@ && $(A64_AR) rcs $@ $^

# $(call a64_test,OUT,SRCS,DEPS): a GoogleTest suite for the card, run under qemu-aarch64.
A64_TESTS :=
define a64_test
$(call a64_program,$(1),$(2),$(3),$(A64_GTEST_LIB) -pthread)
$(1): $(A64_GTEST_LIB)
A64_TESTS += $(1)
endef

# ---- Cortex-M7 (the firmware). The toolchain file holds the compiler flags (e.g. the
# -fno-ivopts workaround): a change to it rebuilds every firmware object.
cm7_obj = $(patsubst %.cpp,$(CM7)/obj/%.o,$(1))
$(CM7)/obj/%.o: %.cpp mk/toolchain-cortexm7.mk
	@mkdir -p $(@D)
	@echo "CM7  $<"
	@$(CM7_CXX) $(CM7_CXXFLAGS) $(FLAGS_$(call topdir,$<)) -I$(CM7)/gen -c $< -o $@
# The sources of libraries NAMES and of every library they need (the firmware links objects).
srcs_of = $(foreach d,$(call dep_closure,$(1)),$(SRCS_$(d)))
