# Build rules shared by every module.mk.
#
# A library declares itself and what it needs once:
#   $(eval $(call library,NAME,SRCS,DEPS,LDLIBS))
# NAME is a short name (core, candrv, ...); DEPS are other libraries' names; LDLIBS are the system
# libraries its own objects need (-lmujoco, ...). A program names only what it uses directly:
#   $(eval $(call host_program,OUT,SRCS,DEPS[,LDLIBS]))
# and its link line is derived: every library it needs, directly or not, each once and before the
# libraries it needs, then the host's port library (hostport: the assert hook), then the union of
# their LDLIBS. A library must be declared before a program that names it, so module files are
# included in dependency order (the root Makefile).

# ---- list functions
uniq_first = $(if $(1),$(firstword $(1)) $(call uniq_first,$(filter-out $(firstword $(1)),$(1))))
reverse = $(if $(1),$(call reverse,$(wordlist 2,$(words $(1)),$(1))) $(firstword $(1)))
dep_walk = $(foreach d,$(1),$(d) $(call dep_walk,$(DEPS_$(d))))
# Every library NAMES need, each once, each before the libraries it needs (static link order:
# a library's last place in the walk comes after every library that needs it).
dep_closure = $(strip $(call reverse,$(call uniq_first,$(call reverse,$(call dep_walk,$(1))))))
ldlibs_of = $(strip $(call uniq_first,$(foreach d,$(call dep_closure,$(1)),$(LDLIBS_$(d)))))

# ---- host objects: the object path mirrors the source path under $(HOST)/obj
host_obj = $(patsubst %.cpp,$(HOST)/obj/%.o,$(1))
topdir = $(firstword $(subst /, ,$(1)))
host_archive = $(HOST)/lib/libgcmsc_$(1).a
host_archives = $(foreach d,$(call dep_closure,$(1)),$(call host_archive,$(d)))

$(HOST)/obj/%.o: %.cpp
	@mkdir -p $(@D)
	@echo "CXX  $<"
	@$(HOST_CXX) $(HOST_CXXFLAGS_COMMON) $(FLAGS_$(call topdir,$<)) -c $< -o $@

# $(call library,NAME,SRCS,DEPS,LDLIBS)
define library
SRCS_$(1) := $(2)
DEPS_$(1) := $(3)
LDLIBS_$(1) := $(4)
$(call host_archive,$(1)): $(call host_obj,$(2))
	@mkdir -p $$(@D)
	@echo "AR   $$@"
	@rm -f $$@ && $(HOST_AR) rcs $$@ $$^
HOST_LIBS += $(call host_archive,$(1))
endef

# A program may only name libraries already declared (their DEPS must be known to derive the link).
check_declared = $(foreach d,$(2),$(if $(filter undefined,$(origin SRCS_$(d))),\
  $(error $(1): library '$(d)' is not declared before it is used (include order))))

# $(call host_program,OUT,SRCS,DEPS[,LDLIBS])
define host_program
$(call check_declared,$(1),$(3))
$(1): $(call host_obj,$(2)) $(call host_archives,$(3) hostport)
	@mkdir -p $$(@D)
	@echo "LD   $$@"
	@$(HOST_CXX) $(HOST_LDFLAGS) -o $$@ $(call host_obj,$(2)) $(call host_archives,$(3) hostport) \
	  $(call ldlibs_of,$(3)) $(4)
endef
