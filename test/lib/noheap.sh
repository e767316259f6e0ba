# Sourced by the no-heap tests: need_lists VAR... fails the test (one failed case, exit 1) unless
# every named symbol list is set; mk/cross-rules.mk defines and exports them, so the tests check
# the same symbols the build wraps.
need_lists() {
  local v
  for v in "$@"; do
    if [ -z "${!v:-}" ]; then
      echo "FAIL $v is not set (mk/cross-rules.mk exports it: run through make, or eval \"\$(make -s noheap-env)\")"
      echo "0 passed, 1 failed"
      exit 1
    fi
  done
}
