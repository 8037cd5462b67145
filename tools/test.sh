#!/usr/bin/env bash
# Test job (CI): set up, build with warnings as errors, run the whole ctest suite; then again
# built by clang under AddressSanitizer + UndefinedBehaviorSanitizer (with float-cast-overflow,
# which gcc lacks); then fuzz the file readers for 30 s each (tools/fuzz.sh); then build the
# shared libraries too and check that an installed flexmb (static and shared, flexmb_fe, the
# CLI and its models) is usable from a user's program through pkg-config and CMake's
# find_package.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-debian.sh --test
jobs=2
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLEXMB_WERROR=ON > /dev/null
cmake --build build -j$jobs
ctest --test-dir build --output-on-failure -j$jobs
cmake -S . -B build-asan -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug -DFLEXMB_SANITIZE=ON \
  -DFLEXMB_WERROR=ON > /dev/null
cmake --build build-asan -j$jobs
ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0 LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp \
  UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j$jobs
tools/fuzz.sh 30
cmake -S . -B build-shared -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
  -DFLEXMB_BUILD_TESTS=OFF -DFLEXMB_WERROR=ON > /dev/null
tools/check-install.sh build build-shared
