#!/bin/sh
# Runs an example that prints "t theta1 E px py pz Lx Ly Lz" rows (and "# ... rtol X" first)
# and checks the invariants of free motion: energy, momentum and angular momentum stay at
# their initial values within 1000 rtol (relative), while the system does move (theta1).
#   check_invariants.sh EXAMPLE [ARGS...]
out=$("$@") || { echo "$1 failed"; exit 1; }
printf '%s\n' "$out"
printf '%s\n' "$out" | awk '
  NR == 1 { if (match($0, /rtol [0-9.eE+-]+/)) rtol = substr($0, RSTART + 5, RLENGTH - 5) + 0 }
  /^#/ { next }
  {
    rows++
    if (rows == 1) { q0 = $2; e0 = $3; for (i = 0; i < 3; i++) { p0[i] = $(4 + i); l0[i] = $(7 + i) } }
    de = ($3 - e0) / e0; if (de < 0) de = -de
    dp = 0; np = 0; dl = 0; nl = 0
    for (i = 0; i < 3; i++) {
      dp += ($(4 + i) - p0[i]) ^ 2; np += p0[i] ^ 2
      dl += ($(7 + i) - l0[i]) ^ 2; nl += l0[i] ^ 2
    }
    dp = sqrt(dp / np); dl = sqrt(dl / nl)
    if (de > we) we = de; if (dp > wp) wp = dp; if (dl > wl) wl = dl
    q = $2
  }
  END {
    tol = 1000 * rtol; moved = q - q0; if (moved < 0) moved = -moved
    printf "largest relative drift: energy %.2e, momentum %.2e, angular momentum %.2e (limit %.1e = 1000 rtol); theta1 moved %.3f rad\n", we, wp, wl, tol, moved
    ok = rtol > 0 && rows >= 2 && we <= tol && wp <= tol && wl <= tol && moved > 0.5
    if (!ok) print "FAILED"
    exit !ok
  }'
