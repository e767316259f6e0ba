# Host toolchain (x86_64 Debian 12, GCC 12).
# ccache is used when present (many output folders share one tree); plain g++ otherwise.
CCACHE := $(shell command -v ccache 2>/dev/null)
HOST_CXX ?= $(CCACHE) g++
HOST_AR ?= ar
EIGEN_INC := -isystem /usr/include/eigen3
HOST_CXXSTD := -std=c++17
# -O3: the primitive's step is ~15 % faster than at -O2 (BM_GcmscStep_AllSources); no fast-math,
# so results are the same IEEE operations.
HOST_OPT ?= -O3 -g
HOST_CXXFLAGS_COMMON := $(HOST_CXXSTD) $(HOST_OPT) -I. $(EIGEN_INC) -MMD -MP

# core/ is real-time code: no heap, no exceptions, no RTTI, strict warnings.
CORE_WARN := -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion \
             -Wcast-align -Wnon-virtual-dtor -Wold-style-cast \
             -Wnull-dereference -Wduplicated-cond -Wlogical-op
CORE_RT := -fno-exceptions -fno-rtti -fno-threadsafe-statics -DEIGEN_NO_MALLOC \
           -fstack-usage
# Per top-level directory flags, picked by the first path component of the source.
FLAGS_core := $(CORE_WARN) $(CORE_RT)
FLAGS_drivers := $(CORE_WARN) $(CORE_RT)
FLAGS_executive := $(CORE_WARN) $(CORE_RT)
FLAGS_board := $(CORE_WARN) $(CORE_RT)
FLAGS_host_sim := -Wall -Wextra -Werror
FLAGS_tools := -Wall -Wextra -Werror
# Tests may switch Eigen's runtime malloc check off (set_is_malloc_allowed).
FLAGS_test := -Wall -Wextra -Werror -DEIGEN_RUNTIME_NO_MALLOC -isystem /usr/include/kdl

HOST_LDFLAGS ?=
GTEST_LIBS := -lgtest -lgtest_main -pthread
BENCH_LIBS := -lbenchmark -pthread
KDL_LIBS := -lorocos-kdl
