# A private X server for a rendering test (sourced): xvfb_start WORK_DIR sets DISPLAY to a
# new Xvfb, xvfb_stop ends it and waits until it is gone. Xvfb -displayfd picks a free display
# number itself and writes it once it accepts connections, so that two servers never race for
# one number (xvfb-run -a does: a server started on the number of one still shutting down
# loses its socket to the dying one, and the client gets "bad X server connection").
xvfb_start() {
  rm -f "$1/xvfb.display"
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$1/xvfb.display" 2>"$1/xvfb.log" &
  xvfb_pid=$!
  i=0
  while [ ! -s "$1/xvfb.display" ] && [ $i -lt 600 ] && kill -0 $xvfb_pid 2>/dev/null; do
    sleep 0.05
    i=$((i + 1))
  done
  [ -s "$1/xvfb.display" ] || { echo "FAIL: Xvfb did not start"; cat "$1/xvfb.log"; return 1; }
  DISPLAY=:$(head -1 "$1/xvfb.display")
  export DISPLAY
}
xvfb_stop() {
  kill $xvfb_pid 2>/dev/null || :
  wait $xvfb_pid 2>/dev/null || :
}
