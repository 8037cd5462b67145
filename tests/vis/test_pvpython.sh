#!/bin/sh
# ParaView's pvpython loads a V3 run's .pvd and renders a frame (skipped, exit 77, without
# pvpython; under a private Xvfb without a display).   test_pvpython.sh FLEXMB SOURCE_DIR WORK_DIR
set -e
flexmb=$1 src=$2 work=$3
command -v pvpython > /dev/null || { echo "skipped: pvpython not installed"; exit 77; }
x=""
if [ -z "${DISPLAY:-}" ]; then
  command -v Xvfb > /dev/null || { echo "skipped: no display and no Xvfb"; exit 77; }
  x=1
fi
mkdir -p "$work"
"$flexmb" run "$src/models/scenarios/V3.yaml" -o "$work/V3.csv" -q --t-final 2 --vtk "$work/v3" --vtk-every 50
rm -f "$work/pv.png"
rc=0
if [ -n "$x" ]; then
  . "$src/tests/vis/xvfb.sh"
  xvfb_start "$work"
  trap xvfb_stop EXIT
fi
pvpython "$src/tests/vis/pv_render.py" "$work/v3/scene.pvd" "$work/pv.png" >"$work/pv.log" 2>&1 || rc=$?
# A private server that refused the connection ("bad X server connection", seen once in a
# sanitizer run on a loaded machine) or is gone is the test's own infrastructure, not the
# rendering: say so, start a fresh server and render once more; any other failure fails.
if [ -n "$x" ] && [ $rc -ne 0 ] &&
  { grep -q "bad X server connection" "$work/pv.log" || ! kill -0 "$xvfb_pid" 2>/dev/null; }; then
  echo "note: pvpython could not use Xvfb on $DISPLAY (exit $rc); the server's log:"
  cat "$work/xvfb.log"
  xvfb_stop
  xvfb_start "$work"
  rc=0
  pvpython "$src/tests/vis/pv_render.py" "$work/v3/scene.pvd" "$work/pv.png" >"$work/pv.log" 2>&1 || rc=$?
fi
if [ $rc -ne 0 ] || [ ! -s "$work/pv.png" ]; then # all it said, to tell why
  echo "FAIL: pvpython exit $rc, picture $(test -s "$work/pv.png" && echo written || echo missing)"
  cat "$work/pv.log"
  exit 1
fi
grep -v "^$" "$work/pv.log" | tail -3
echo "pvpython rendered $work/pv.png"
