#!/bin/sh
# The layers of src/ (docs/architecture.md), lowest first. A file may include the headers of
# its own folder and of folders of a lower rank, never of a higher or an equal other one;
# a public header (include/flexmb/X.h) belongs to the layer that implements it.
#   tools/check_layers.sh [SOURCE_DIR]      exit 1 and one line per violation
top=${1:-$(dirname "$0")/..}
cd "$top" || exit 2

rank() {
  case $1 in
  util) echo 0 ;;
  engine) echo 1 ;;
  compiler | integrate | contact) echo 2 ;;
  io) echo 3 ;;
  run | fe) echo 4 ;;
  mission | capture) echo 5 ;;
  study) echo 6 ;;
  *) echo 99 ;;
  esac
}

# layer of a public header
public_layer() {
  case $1 in
  error.h | version.h) echo util ;;
  flexmb.h) echo engine ;;
  collision.h) echo contact ;;
  files.h | vtk.h) echo io ;;
  fe.h) echo fe ;;
  run.h | compare.h) echo run ;;
  mission.h) echo mission ;;
  capture.h) echo capture ;;
  study.h) echo study ;;
  *) echo unknown ;;
  esac
}

# the project's includes of a file: "path" and <flexmb/...>
includes() {
  sed -n -e 's/^[ \t]*#[ \t]*include[ \t]*"\([^"]*\)".*/\1/p' \
    -e 's/^[ \t]*#[ \t]*include[ \t]*<\(flexmb\/[^>]*\)>.*/\1/p' "$1"
}

bad=0
check() { # file, its layer, included path
  inc=$3
  case $inc in
  flexmb/*) to=$(public_layer "${inc#flexmb/}") ;;
  */*) to=${inc%%/*} ;;
  *) return ;; # a header of the file's own folder
  esac
  [ "$to" = "$2" ] && return
  if [ "$(rank "$to")" -ge "$(rank "$2")" ]; then
    echo "$1: layer '$2' includes \"$inc\" of layer '$to' (rank $(rank "$to") >= $(rank "$2"))"
    bad=1
  fi
}

for f in $(find src -name '*.[ch]' | sort); do
  layer=$(echo "$f" | cut -d/ -f2)
  [ "$(rank "$layer")" = 99 ] && { echo "$f: not in a known layer"; bad=1; continue; }
  for inc in $(includes "$f"); do
    check "$f" "$layer" "$inc"
  done
done
for f in include/flexmb/*.h; do
  layer=$(public_layer "$(basename "$f")")
  [ "$layer" = unknown ] && { echo "$f: public header of no known layer"; bad=1; continue; }
  for inc in $(includes "$f"); do
    check "$f" "$layer" "$inc"
  done
done
[ $bad = 0 ] && echo "layers: every include points to the same or a lower layer"
exit $bad
