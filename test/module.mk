# test/: one folder per part of the tree, mirroring it; each has its own module.mk. Shell tests
# anywhere below test/ named *_test.sh are run too (test/run.sh).
include test/core/module.mk
include test/drivers/module.mk
include test/executive/module.mk
include test/host_sim/module.mk
include test/board/module.mk
include test/tools/module.mk
include test/bench/module.mk
TEST_SCRIPTS += $(sort $(shell find test -name '*_test.sh'))
# SAN=1 leaves some scripts out (the root Makefile says which and why).

# make mutation: plant each one-line bug of test/mutation/mutants.txt in a copy of the tree and
# expect the host unit suites to fail on it (minutes; not part of make test).
.PHONY: mutation
mutation:
	@python3 test/mutation/mutate.py
