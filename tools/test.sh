#!/usr/bin/env bash
# Test job: set up, build, run the whole ctest suite; then again under AddressSanitizer +
# UndefinedBehaviorSanitizer; then check that an installed flexmb is usable from a user's
# program through pkg-config and CMake's find_package.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh
jobs=2
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j$jobs
ctest --test-dir build --output-on-failure -j$jobs
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DFLEXMB_SANITIZE=ON > /dev/null
cmake --build build-asan -j$jobs
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j$jobs
tools/check-install.sh build
