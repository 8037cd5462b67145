#!/usr/bin/env bash
# Installs flexmb's build and test dependencies from Debian's packages (idempotent).
set -euo pipefail
pkgs=(build-essential cmake pkg-config libfyaml-dev liblapack-dev libblas-dev
      libsuitesparse-dev libsundials-dev libccd-dev gnuplot-nox
      libmujoco-dev valgrind) # the last two: optional performance tools (docs/performance.md)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
