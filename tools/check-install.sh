#!/usr/bin/env bash
# Installs the build in BUILD_DIR into a temporary prefix and builds a small user program
# against it twice: with pkg-config and with CMake's find_package(flexmb).
set -euo pipefail
build=${1:-build}
prefix=$(mktemp -d)
work=$(mktemp -d)
trap 'rm -rf "$prefix" "$work"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
cat > "$work/user.c" <<'C'
#include <flexmb/files.h>
#include <stdio.h>
int main(int argc, char **argv) {
  fmb_error err;
  fmb_model *m = fmb_model_load(argv[argc - 1], &err);
  if (!m) { char b[2048]; fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b)); return 1; }
  printf("%s: %d bodies, %d coordinates\n", fmb_model_name(m), fmb_model_nbody(m), fmb_model_ny(m));
  fmb_model_free(m);
  return 0;
}
C
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig:$prefix/lib/$(gcc -print-multiarch)/pkgconfig"
cc -std=c11 -Wall -Wextra -Werror "$work/user.c" -o "$work/user_pc" \
  $(pkg-config --cflags flexmb) $(pkg-config --libs --static flexmb)
LD_LIBRARY_PATH="$prefix/lib:$prefix/lib/$(gcc -print-multiarch)" "$work/user_pc" models/post_impact_rigid.yaml
mkdir -p "$work/cm"
cat > "$work/cm/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.18)
project(user C)
find_package(flexmb REQUIRED)
add_executable(user ../user.c)
target_link_libraries(user PRIVATE flexmb::flexmb)
CM
cmake -S "$work/cm" -B "$work/cm/build" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$work/cm/build" > /dev/null
"$work/cm/build/user" models/pre_impact_rigid.yaml
echo "install check: pkg-config and find_package(flexmb) both work"
