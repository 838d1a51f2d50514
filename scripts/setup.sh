#!/usr/bin/env bash
# Installs the Debian packages in scripts/packages.txt. Idempotent: when every package is already
# installed it only runs dpkg-query and returns, without touching the network.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mapfile -t pkgs < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$here/packages.txt" | grep -v '^$')

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

need_i386=0
for p in "${pkgs[@]}"; do [[ $p == *:i386 ]] && need_i386=1; done
if [ "$need_i386" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx i386; then
  echo "setup: adding the i386 architecture (Debian multiarch) for the Geode cross build"
  $sudo dpkg --add-architecture i386
  rm -f /var/lib/apt/periodic/naokit-updated 2>/dev/null || true
fi

# One dpkg-query for all: names as dpkg prints them ("name" for arch-all, "name:arch" for multiarch).
native=$(dpkg --print-architecture)
declare -A have=()
while IFS=$'\t' read -r name status; do
  [ "$status" = "installed" ] && have[$name]=1
done < <(dpkg-query -W -f='${binary:Package}\t${db:Status-Status}\n' 2>/dev/null)
missing=()
for p in "${pkgs[@]}"; do
  if [[ $p == *:* ]]; then
    [ -n "${have[$p]:-}" ] || missing+=("$p")
  else
    [ -n "${have[$p]:-}" ] || [ -n "${have[$p:$native]:-}" ] || missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#pkgs[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${#missing[@]} of ${#pkgs[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
