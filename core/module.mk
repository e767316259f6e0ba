# core/: the primitive, the arm model, the joint servo and the uplink protocol; one library with
# no dependencies (core/README.md).
$(eval $(call library,core,$(shell find core -name '*.cpp' | sort),,))
