#!/usr/bin/env bash
# No heap, no exceptions in core, proven on the built library (STYLE.md rule 7):
# every object in libgcmsc_core.a is listed with nm and the test fails if any of them defines or
# references an allocator or exception symbol. Then the check is run on copies of the archive
# with a planted violation (a `new` whose pointer escapes, a malloc, a throw) and must fail on
# each, so a pass above cannot be vacuous.
#
# Forbidden: the symbol lists of mk/cross-rules.mk, exported by make (NOHEAP_C_SYMS,
# NOHEAP_EXC_SYMS, NOHEAP_CORE_SYMS: exact names; NOHEAP_CORE_PATTERNS: regular expressions over
# demangled names, every operator new / delete and std::__throw_*). The test fails when they
# are not in the environment: run it through make, or first
#   eval "$(make -s noheap-env)"
# Allowed: libm (sin, cos, sqrt, ...), gcmsc::assertFailed (the assert hook each target links).
# A class with a virtual destructor would pull in `operator delete` through its deleting
# destructor and is therefore rejected as well: core interfaces use protected non-virtual
# destructors.
#
# The archive: $GCMSC_CORE_LIB, else <O>/host/lib/libgcmsc_core.a with <O> taken from
# TEST_LOG_DIR=<O>/test-logs, which `make test` sets (default O=build).
set -u
lib=${GCMSC_CORE_LIB:-$(dirname "${TEST_LOG_DIR:-build/test-logs}")/host/lib/libgcmsc_core.a}
cxx=${HOST_CXX:-g++}
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }

. "$(dirname "$0")/../../lib/noheap.sh"
need_lists NOHEAP_C_SYMS NOHEAP_EXC_SYMS NOHEAP_CORE_SYMS NOHEAP_CORE_PATTERNS
# shellcheck disable=SC2086
forbidden="^($(echo $NOHEAP_C_SYMS $NOHEAP_EXC_SYMS $NOHEAP_CORE_SYMS | tr ' ' '|'))\$|$(echo $NOHEAP_CORE_PATTERNS | tr ' ' '|')"

# Prints "member: symbol" for every forbidden symbol (defined or referenced) in archive $1.
violations() {
  nm -A -C "$1" 2>/dev/null |
    sed -nE 's/^[^:]+:([^:]+):[[:space:]]*[0-9a-fA-F]*[[:space:]]+[A-Za-z?-][[:space:]]+(.*)$/\1: \2/p' |
    awk -v re="$forbidden" '{ m = $1; s = substr($0, length(m) + 2); if (s ~ re) print m " " s }'
}

# 0 when archive $1 is clean, 1 (listing the offenders) otherwise.
check() {
  local v
  v=$(violations "$1")
  if [ -n "$v" ]; then
    echo "$v" | sed 's/^/     forbidden symbol in /'
    return 1
  fi
  return 0
}

if [ ! -f "$lib" ]; then
  bad "core library not found: $lib (build it first: make O=<dir> all)"
  echo "$pass passed, $fail failed"
  exit 1
fi

# The archive must hold objects and symbols, or a clean result would mean nothing.
members=$(ar t "$lib" | wc -l)
symbols=$(nm -A "$lib" 2>/dev/null | grep -c ' [TtWw] ')
if [ "$members" -gt 0 ] && [ "$symbols" -gt 0 ]; then
  ok "$lib holds $members objects, $symbols defined functions"
else
  bad "$lib is empty ($members objects, $symbols functions)"
fi

if check "$lib"; then
  ok "no allocator, exception or unwinding symbol in $(basename "$lib")"
else
  bad "allocator / exception symbols in $(basename "$lib")"
fi

# Planted violations: each must make the check fail.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/planted_new.cpp" <<'CPP'
int* volatile planted_sink;
void plantedNew() { planted_sink = new int(42); }  // the pointer escapes: new cannot be elided
CPP
cat >"$tmp/planted_malloc.cpp" <<'CPP'
#include <cstdlib>
void* volatile planted_sink2;
void plantedMalloc() { planted_sink2 = std::malloc(64); }
CPP
cat >"$tmp/planted_throw.cpp" <<'CPP'
void plantedThrow(int x) { if (x > 0) throw x; }  // compiled WITH exceptions, as a slip would be
CPP
for p in new malloc throw; do
  flags="-std=c++17 -O2 -fno-rtti"
  [ "$p" = throw ] || flags="$flags -fno-exceptions"
  if ! $cxx $flags -c "$tmp/planted_$p.cpp" -o "$tmp/planted_$p.o" 2>"$tmp/cc.log"; then
    bad "could not compile the planted $p object: $(head -1 "$tmp/cc.log")"
    continue
  fi
  cp "$lib" "$tmp/planted_$p.a"
  ar rs "$tmp/planted_$p.a" "$tmp/planted_$p.o" 2>/dev/null
  if check "$tmp/planted_$p.a" >"$tmp/check.log"; then
    bad "the check missed a planted $p"
  else
    ok "the check catches a planted $p: $(head -1 "$tmp/check.log" | sed 's/^ *//')"
  fi
done

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
