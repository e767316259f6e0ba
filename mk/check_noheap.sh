#!/usr/bin/env bash
# The nm half of the no-heap/no-exceptions proof (STYLE.md rule 7): fails when an object or ELF
# defines or references any of the given symbols (allocators, operator new/delete, the exception
# allocator and thrower). The link-time half is -Wl,--wrap=... in mk/cross-rules.mk.
#   check_noheap.sh [--nm NM] FILE SYMBOL...
set -euo pipefail
nm_tool=nm
if [ "${1:-}" = --nm ]; then nm_tool=$2; shift 2; fi
file=${1:?usage: check_noheap.sh [--nm NM] FILE SYMBOL...}
shift
[ $# -gt 0 ] || { echo "check_noheap: no symbols given" >&2; exit 2; }
[ -f "$file" ] || { echo "check_noheap: no such file: $file" >&2; exit 2; }
syms=$("$nm_tool" "$file" 2>/dev/null | awk '{print $NF}' | sort -u) || {
  echo "check_noheap: $nm_tool cannot read $file" >&2; exit 2; }
found=()
for s in "$@"; do
  # Exact names, and their wrapped forms (__wrap_x / __real_x mean the name was referenced).
  if grep -qxF -e "$s" -e "__wrap_$s" -e "__real_$s" <<<"$syms"; then found+=("$s"); fi
done
if [ ${#found[@]} -gt 0 ]; then
  echo "check_noheap: FAIL $file holds: ${found[*]}" >&2
  exit 1
fi
echo "NOHEAP $file: none of $# symbols"
