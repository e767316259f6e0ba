#!/usr/bin/env bash
# Installs the Debian packages GCMSC needs, only those missing. Idempotent.
# --check: exit 1 if anything is missing, install nothing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mapfile -t pkgs < <(grep -hvE '^\s*(#|$)' "$here"/deps*.txt | awk '{print $1}' | sort -u)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  [ "${1:-}" = --check ] || echo "deps: all ${#pkgs[@]} packages present"
  exit 0
fi
if [ "${1:-}" = --check ]; then exit 1; fi
echo "deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
# Packages of a foreign architecture (name:arch, e.g. libsodium-dev:arm64) need it enabled.
for arch in $(printf '%s\n' "${missing[@]}" | sed -n 's/.*:\([a-z0-9]*\)$/\1/p' | sort -u); do
  dpkg --print-foreign-architectures | grep -qx "$arch" || $SUDO dpkg --add-architecture "$arch"
done
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
