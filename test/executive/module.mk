# test/executive: executive_tests, on the host and cross-built for the card.
EXEC_TEST_SRCS := $(sort $(wildcard test/executive/*_test.cpp))
EXEC_TESTS := $(HOST)/test/executive_tests
$(eval $(call host_program,$(EXEC_TESTS),$(EXEC_TEST_SRCS),executive devemu,$(GTEST_LIBS)))
TEST_BINS += $(EXEC_TESTS)
$(eval $(call a64_test,$(A64)/test/executive_tests,$(EXEC_TEST_SRCS),executive devemu))
