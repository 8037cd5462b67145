#!/usr/bin/env bash
# Checks that an installed flexmb is usable the way a user uses it (docs/install.md,
# "Install"). For each BUILD_DIR (default: build-shared; a directory without CMakeCache.txt is
# configured with -DBUILD_SHARED_LIBS=ON -DFLEXMB_BUILD_TESTS=OFF first) it builds, installs
# into a temporary prefix, and then:
#   - checks that no installed pkg-config or CMake file names an absolute path;
#   - with the shared libraries, checks that libflexmb.so and libflexmb_fe.so export exactly
#     the functions the installed headers declare (tools/check_exports.sh);
#   - builds a small user program (a model loaded with flexmb, a small plate solved with
#     flexmb_fe, the version from <flexmb/version.h>) against the static libraries and, when
#     the build has them, against the shared ones, each through pkg-config and through
#     find_package(flexmb); readelf -d must show NEEDED libflexmb.so.0 and libflexmb_fe.so.0
#     for the shared links and neither for the static ones; every program runs on an
#     installed model and reports the version pkg-config and the CMake package report;
#   - builds the user's loops of examples/ (quick_start.c, pd_loop.c: public headers only)
#     the same two ways, with -Werror, and runs them on the installed models: the README's
#     example, a 1 kHz and a 50 Hz PD loop with the run's guards, and the guard stopping a step
#     too large for the model before it moves;
#   - runs the installed CLI on an installed scenario and on the installed own-spacecraft
#     example (models/examples) and its solar-array variant (whose modal file is in
#     models/structures), and checks that it finds the installed models beside itself;
#   - when the build has them, imports the installed Python package from the prefix's
#     site-packages and runs the installed MEX in Octave, each on an installed scenario;
#   - moves the prefix elsewhere and does the pkg-config build, the CLI run and the bindings'
#     runs again.
# Fails unless at least one shared build was checked.
#   tools/check-install.sh [BUILD_DIR...]        e.g. tools/check-install.sh build build-shared
set -euo pipefail
cd "$(dirname "$0")/.."
src=$(pwd)
[ $# -gt 0 ] || set -- build-shared
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
shared_checked=0

fail() {
  echo "check-install: $*" >&2
  exit 1
}
cache_value() { # build dir, variable
  sed -n "s/^$2:[A-Z]*=//p" "$1/CMakeCache.txt"
}

cat > "$work/user.c" <<'C'
/* A user's program: flexmb (a model file) and flexmb_fe (a small clamped plate). */
#include <flexmb/fe.h>
#include <flexmb/files.h>
#include <flexmb/version.h>
#include <stdio.h>

int main(int argc, char **argv) {
  char b[2048];
  fmb_error err;
  fmb_model *m = fmb_model_load(argv[argc - 1], &err);
  if (!m) {
    fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b));
    return 1;
  }
  fmb_fe_plate p;
  fmb_fe_plate_default(&p);
  p.length = 2, p.width = 1, p.thickness = 0.02, p.density = 30, p.youngs = 8e9;
  p.nx = 4, p.nz = 8;
  fmb_fe_options o;
  fmb_fe_options_default(&o);
  o.n_modes = 2;
  fmb_fe_modes *r = NULL;
  if (fmb_fe_solve(&p, &o, &r, &err) != FMB_OK) {
    fprintf(stderr, "%s\n", fmb_error_format(&err, b, sizeof b));
    return 1;
  }
  printf("version %s: %s: %d bodies, %d coordinates; plate f1 = %.4f Hz\n", FMB_VERSION_STRING,
         fmb_model_name(m), fmb_model_nbody(m), fmb_model_ny(m), r->freq_hz[0]);
  fmb_fe_modes_free(r);
  fmb_model_free(m);
  return 0;
}
C
cat > "$work/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.18)
project(user C)
find_package(flexmb 0.1 REQUIRED COMPONENTS fe)
add_executable(user user.c)
target_link_libraries(user PRIVATE flexmb::flexmb flexmb::flexmb_fe)
file(WRITE ${CMAKE_BINARY_DIR}/found.txt
  "${flexmb_VERSION} ${flexmb_HAVE_SHARED} ${flexmb_MODELS_DIR}\n")
CM

mkdir -p "$work/ex"
cat > "$work/ex/CMakeLists.txt" <<CM
cmake_minimum_required(VERSION 3.18)
project(loops C)
find_package(flexmb 0.1 REQUIRED)
foreach(p quick_start pd_loop)
  add_executable(\${p} $src/examples/\${p}.c)
  target_compile_options(\${p} PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(\${p} PRIVATE flexmb::flexmb m)
endforeach()
CM

# run_loops DIR KIND PREFIX LIBDIR: the examples' loops built in DIR run on installed models
run_loops() {
  local out models="$3/share/flexmb/models"
  out=$(LD_LIBRARY_PATH="$3/$4" "$1/quick_start" "$models/post_impact_rigid.yaml") ||
    fail "$1/quick_start failed: $out"
  case $out in "t = 20 s, kinetic energy "*) ;; *) fail "$1/quick_start: $out" ;; esac
  for rate in 1000 50; do
    out=$(LD_LIBRARY_PATH="$3/$4" "$1/pd_loop" "$models/post_impact_flex.yaml" --rate $rate \
      --dt 0.001 --seconds 1) || fail "$1/pd_loop at $rate Hz failed: $out"
    case $out in *"(checked), 1001 samples, 0 warnings"*) ;; *) fail "$1/pd_loop: $out" ;; esac
  done
  out=$(LD_LIBRARY_PATH="$3/$4" "$1/pd_loop" "$models/post_impact_flex.yaml" --rate 20 \
    --dt 0.05) && fail "$1/pd_loop took a step of 0.05 s on the 13.5 Hz coupled system"
  case $out in "stopped after 0 steps: dt: dt = 0.05 s is too large"*) ;;
  *) fail "$1/pd_loop at dt = 0.05 s: $out" ;; esac
  echo "  $2: examples quick_start and pd_loop (1 kHz, 50 Hz held, the guard at dt = 0.05 s)"
}

# check_links PROGRAM KIND: readelf -d agrees with KIND (static | shared)
check_links() {
  local needed
  needed=$(readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(libflexmb[^]]*\)\].*/\1/p' | sort | tr '\n' ' ')
  if [ "$2" = shared ]; then
    [ "$needed" = "libflexmb.so.0 libflexmb_fe.so.0 " ] ||
      fail "$1: a shared link needs libflexmb.so.0 and libflexmb_fe.so.0, readelf -d: '$needed'"
  else
    [ -z "$needed" ] || fail "$1: a static link needs no libflexmb*.so, readelf -d: '$needed'"
  fi
  echo "  $(basename "$1"): readelf -d: NEEDED ${needed:-no libflexmb*.so}"
}
# run_user PROGRAM KIND PREFIX LIBDIR: runs it on an installed model, checks the version
run_user() {
  local out
  out=$(LD_LIBRARY_PATH="$3/$4" "$1" "$3/share/flexmb/models/post_impact_rigid.yaml")
  echo "  $2: $out"
  case $out in
  "version $version: "*) ;;
  *) fail "$1: expected version $version, got: $out" ;;
  esac
  if [ "$2" = shared ]; then
    LD_LIBRARY_PATH="$3/$4" ldd "$1" | grep -q "libflexmb.so.0 => $3/$4/libflexmb.so.0" ||
      fail "$1 does not load libflexmb.so.0 from $3/$4"
  fi
}

# check_bindings BUILD_DIR PREFIX: when the build has them, the installed Python package
# (imported from the prefix's site-packages, nothing else on PYTHONPATH) and the installed MEX
# (share/flexmb/matlab) run an installed scenario.
check_bindings() {
  local pydir py out scen="$2/share/flexmb/models/scenarios/V1.yaml"
  pydir=$(cache_value "$1" FLEXMB_PYTHON_INSTALL_DIR)
  py=$(cache_value "$1" FLEXMB_PYTHON_EXECUTABLE)
  if [ -n "$pydir" ] && [ -f "$1/python/flexmb/__init__.py" ]; then
    [ -f "$2/$pydir/flexmb/__init__.py" ] || fail "the Python package is not in $2/$pydir"
    out=$(cd "$work" && PYTHONPATH="$2/$pydir" "$py" -c '
import sys, flexmb
assert flexmb.__file__.startswith(sys.argv[1]), flexmb.__file__
r = flexmb.run(sys.argv[2], overrides={"t_final": 0.5})
assert len(r["t"]) == 51 and r.summary["completed"], r
print("flexmb %s from %s: V1 to 0.5 s, %d rows" % (flexmb.__version__, sys.argv[1], len(r["t"])))
' "$2/$pydir" "$scen") || fail "the installed Python package does not run V1"
    echo "  Python: $out"
  fi
  if [ -f "$1/matlab/flexmb_mex.mex" ] && command -v octave-cli > /dev/null; then
    [ -f "$2/share/flexmb/matlab/flexmb_mex.mex" ] || fail "the MEX is not installed"
    out=$(cd "$work" && octave-cli --no-gui --norc --quiet --eval \
      "addpath('$2/share/flexmb/matlab'); r = flexmb_mex('run', '$scen', {'t_final=0.5'}); printf('%d\n', numel(r.t))" 2> /dev/null)
    [ "$out" = 51 ] || fail "the installed MEX does not run V1 (got '$out')"
    echo "  Octave: flexmb_mex('run', V1) from the installed tree, 51 rows"
  fi
}

for b in "$@"; do
  if [ ! -f "$b/CMakeCache.txt" ]; then
    echo "== configuring $b (shared and static libraries)"
    cmake -S "$src" -B "$b" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
      -DFLEXMB_BUILD_TESTS=OFF > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
  fi
  cmake --build "$b" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
  shared=$(cache_value "$b" BUILD_SHARED_LIBS)
  libdir=$(cache_value "$b" CMAKE_INSTALL_LIBDIR)
  version=$(sed -n 's/^#define FMB_VERSION_STRING "\(.*\)"/\1/p' "$b/include/flexmb/version.h")
  prefix="$work/prefix-$(basename "$b")"
  echo "== $b (BUILD_SHARED_LIBS=${shared:-OFF}) installed into a temporary prefix"
  cmake --install "$b" --prefix "$prefix" > /dev/null
  [ -f "$prefix/include/flexmb/version.h" ] || fail "version.h is not installed"
  [ -f "$prefix/include/flexmb/fe.h" ] && [ -f "$prefix/$libdir/libflexmb_fe.a" ] ||
    fail "fe.h and libflexmb_fe.a are not installed together"
  if grep -rn "$src\|$work\|/usr/" "$prefix/$libdir/pkgconfig" "$prefix/$libdir/cmake/flexmb"; then
    fail "an installed pkg-config or CMake file names an absolute path (above)"
  fi
  export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
  [ "$(pkg-config --modversion flexmb)" = "$version" ] || fail "pkg-config version differs"

  kinds=static
  case ${shared^^} in ON | TRUE | 1 | YES) kinds="static shared" ;; esac
  if [ "$kinds" != static ]; then # the installed libraries export the installed headers' API
    inc="$prefix/include/flexmb"
    "$src/tools/check_exports.sh" "$prefix/$libdir/libflexmb.so" $(ls "$inc"/*.h | grep -v '/fe\.h$') ||
      fail "libflexmb.so exports other symbols than its public headers declare (above)"
    "$src/tools/check_exports.sh" "$prefix/$libdir/libflexmb_fe.so" "$inc/fe.h" ||
      fail "libflexmb_fe.so exports other symbols than fe.h declares (above)"
  fi
  for kind in $kinds; do
    # pkg-config: flexmb-static / flexmb_fe-static always link the static libraries;
    # flexmb / flexmb_fe the shared ones when they are installed
    if [ $kind = static ]; then pcs="flexmb_fe-static flexmb-static"; else pcs="flexmb_fe flexmb"; fi
    cc -std=c11 -Wall -Wextra -Werror "$work/user.c" -o "$work/user_pc_$kind" \
      $(pkg-config --cflags --libs $pcs)
    check_links "$work/user_pc_$kind" $kind
    run_user "$work/user_pc_$kind" "$kind (pkg-config)" "$prefix" "$libdir"
    if [ $kind = static ]; then pc=flexmb-static; else pc=flexmb; fi
    mkdir -p "$work/loops_pc_$kind"
    for p in quick_start pd_loop; do
      cc -std=c11 -Wall -Wextra -Werror "$src/examples/$p.c" -o "$work/loops_pc_$kind/$p" \
        $(pkg-config --cflags --libs $pc) -lm
    done
    run_loops "$work/loops_pc_$kind" "$kind (pkg-config)" "$prefix" "$libdir"
    if [ "$kinds" = static ]; then # no shared library: flexmb and flexmb_fe are the static ones
      cc -std=c11 "$work/user.c" -o "$work/user_pc_default" $(pkg-config --cflags --libs flexmb_fe flexmb)
      check_links "$work/user_pc_default" static
      run_user "$work/user_pc_default" "static (pkg-config flexmb_fe flexmb)" "$prefix" "$libdir"
    fi
    # find_package(flexmb): flexmb::flexmb is the shared library when installed, unless
    # flexmb_USE_STATIC_LIBS is ON
    use_static=OFF
    [ $kind = static ] && use_static=ON
    cmake -S "$work" -B "$work/cm_$kind" -DCMAKE_PREFIX_PATH="$prefix" \
      -Dflexmb_USE_STATIC_LIBS=$use_static > "$work/cm.log" || { cat "$work/cm.log"; exit 1; }
    cmake --build "$work/cm_$kind" > "$work/cm.log" || { cat "$work/cm.log"; exit 1; }
    read -r cm_version cm_shared cm_models < "$work/cm_$kind/found.txt"
    [ "$cm_version" = "$version" ] || fail "find_package(flexmb) version $cm_version"
    [ -f "$cm_models/scenarios/V1.yaml" ] || fail "flexmb_MODELS_DIR $cm_models has no models"
    check_links "$work/cm_$kind/user" $kind
    run_user "$work/cm_$kind/user" "$kind (find_package)" "$prefix" "$libdir"
    cmake -S "$work/ex" -B "$work/ex_$kind" -DCMAKE_PREFIX_PATH="$prefix" \
      -Dflexmb_USE_STATIC_LIBS=$use_static > "$work/cm.log" || { cat "$work/cm.log"; exit 1; }
    cmake --build "$work/ex_$kind" > "$work/cm.log" || { cat "$work/cm.log"; exit 1; }
    run_loops "$work/ex_$kind" "$kind (find_package)" "$prefix" "$libdir"
    [ $kind = shared ] && shared_checked=1
  done

  # the installed CLI on an installed scenario; it finds the installed models beside itself
  (cd "$work" && "$prefix/bin/flexmb" run "$prefix/share/flexmb/models/scenarios/V1.yaml" \
    -o "$work/v1.csv" -q --t-final 0.5) || fail "the installed CLI failed on V1"
  [ "$(wc -l < "$work/v1.csv")" = 52 ] || fail "V1 to 0.5 s should write a header and 51 rows"
  found=$(cd / && "$prefix/bin/flexmb" --models-dir)
  [ "$found" = "$(cd "$prefix/share/flexmb/models" && pwd -P)" ] ||
    fail "the installed CLI finds the models in '$found', not in the installed tree"
  echo "  CLI: flexmb run V1 (51 rows), models found in the installed tree"
  # the own-spacecraft example (docs/own_spacecraft.md): its model, URDF arm and modal file
  # are installed with it and found relative to the installed scenario
  (cd "$work" && "$prefix/bin/flexmb" run \
    "$("$prefix/bin/flexmb" --models-dir)/examples/scenarios/own_spacecraft.yaml" \
    -o "$work/own.csv" -q --set t_final=0.5 2> "$work/own.err") ||
    { cat "$work/own.err"; fail "the installed CLI failed on the own-spacecraft example"; }
  [ "$(wc -l < "$work/own.csv")" = 27 ] || fail "the example to 0.5 s should write a header and 26 rows"
  grep -q '"warnings": 0,' "$work/own.summary.json" || fail "the installed example's run is not healthy"
  echo "  CLI: flexmb run examples/scenarios/own_spacecraft.yaml (26 rows, healthy)"
  # its variant with the shipped solar arrays: the modal file is found in the installed
  # structures/ through the model's relative path
  (cd "$work" && "$prefix/bin/flexmb" run \
    "$("$prefix/bin/flexmb" --models-dir)/examples/scenarios/own_spacecraft_array.yaml" \
    -o "$work/own_array.csv" -q --set t_final=0.5 2> "$work/own_array.err") ||
    { cat "$work/own_array.err"; fail "the installed CLI failed on the solar-array example"; }
  [ "$(wc -l < "$work/own_array.csv")" = 27 ] || fail "the array example to 0.5 s should write a header and 26 rows"
  grep -q '"warnings": 0,' "$work/own_array.summary.json" || fail "the installed array example's run is not healthy"
  echo "  CLI: flexmb run examples/scenarios/own_spacecraft_array.yaml (26 rows, healthy)"
  check_bindings "$b" "$prefix"

  # the prefix moved: pkg-config and the CLI still work
  moved="$work/moved-$(basename "$b")"
  mv "$prefix" "$moved"
  export PKG_CONFIG_PATH="$moved/$libdir/pkgconfig"
  kind=${kinds##* }
  if [ $kind = static ]; then pcs="flexmb_fe-static flexmb-static"; else pcs="flexmb_fe flexmb"; fi
  cc -std=c11 "$work/user.c" -o "$work/user_moved" $(pkg-config --cflags --libs $pcs)
  run_user "$work/user_moved" "$kind (pkg-config, prefix moved)" "$moved" "$libdir"
  [ "$(cd / && "$moved/bin/flexmb" --models-dir)" = "$(cd "$moved/share/flexmb/models" && pwd -P)" ] ||
    fail "the moved CLI does not find its models"
  echo "  CLI: models found after the move"
  check_bindings "$b" "$moved"
done
[ $shared_checked = 1 ] || fail "no shared build was checked (give a build with BUILD_SHARED_LIBS=ON)"
echo "install check: static and shared libraries, pkg-config and find_package(flexmb), flexmb_fe, the CLI and its models, and the bindings when built all work"
