#!/usr/bin/python3
"""The target spacecraft's pose and the base's attitude change of a mission CSV, for the
mission figures (tools/plot_missions.sh).

  tools/mission_target.py RUN.csv OUT.dat [--lock T]

OUT.dat (comma-separated, a header line): t, the target centroid C'10 in the inertial frame
(cx cy cz, m), the target frame's x-y-z Euler angles (calpha cbeta cgamma, deg), the base
attitude change since the lock at T (dalpha dbeta dgamma, deg; 0 before it) and the base's
angular velocity in the inertial frame (wx wy wz, deg/s; eq. 18: w = N(Psi) dPsi/dt).

C'10 comes from the CSV's task frame: for a joint plan (berthing) the task frame is link 7's
centroid frame (C10, A_0,10) and the target is welded to it (conventions §3):
C'10 = C10 + A_0,10 [0, 0, 2.24], the target frame A_0,10 P1; for a circle plan the task
frame is the target's own (task_body B10p), taken as it is (the file's `phi` column tells).
"""
import csv
import math
import sys

OFFSET = (0.0, 0.0, 2.24)  # C'10 - C10 in B10's frame (conventions §3)
P1 = ((0, 1, 0), (0, 0, 1), (1, 0, 0))


def euler_matrix(a, b, g):
    """A = Rx(a) Ry(b) Rz(g) (eq. 29 with the corrected Ry)."""
    ca, sa, cb, sb, cg, sg = math.cos(a), math.sin(a), math.cos(b), math.sin(b), math.cos(g), math.sin(g)
    return ((cb * cg, -cb * sg, sb),
            (sa * sb * cg + ca * sg, -sa * sb * sg + ca * cg, -sa * cb),
            (-ca * sb * cg + sa * sg, ca * sb * sg + sa * cg, ca * cb))


def matrix_euler(A):
    b = math.asin(max(-1.0, min(1.0, A[0][2])))
    return math.atan2(-A[1][2], A[2][2]), b, math.atan2(-A[0][1], A[0][0])


def mul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def target_pose(row, joint_plan):
    """C'10 (m) and the target frame's Euler angles (rad) of a CSV row."""
    p = [float(row["target_" + k]) for k in "xyz"]
    e = [float(row["target_" + k]) for k in ("alpha", "beta", "gamma")]
    if not joint_plan:
        return p, e
    A = euler_matrix(*e)
    c = [p[i] + sum(A[i][k] * OFFSET[k] for k in range(3)) for i in range(3)]
    return c, list(matrix_euler(mul(A, P1)))


def main():
    args = sys.argv[1:]
    lock = None
    if "--lock" in args:
        i = args.index("--lock")
        lock = float(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        raise SystemExit(__doc__)
    rows = list(csv.DictReader(open(args[0])))
    joint_plan = "phi" not in rows[0]
    ref = None
    prev = None
    d = 180.0 / math.pi
    with open(args[1], "w") as f:
        f.write("t,cx,cy,cz,calpha,cbeta,cgamma,dalpha,dbeta,dgamma,wx,wy,wz\n")
        for r in rows:
            t = float(r["t"])
            c, e = target_pose(r, joint_plan)
            if prev:  # continuous angles: alpha and gamma nearest the last row's
                e = [e[k] + 2 * math.pi * round((prev[k] - e[k]) / (2 * math.pi)) for k in range(3)]
            prev = e
            psi = [float(r[k]) for k in ("alpha1", "beta1", "gamma1")]
            dpsi = [float(r[k]) for k in ("dalpha1", "dbeta1", "dgamma1")]
            if lock is not None and ref is None and t >= lock:
                ref = psi
            dd = [(psi[k] - ref[k]) * d if ref else 0.0 for k in range(3)]
            a, b = psi[0], psi[1]  # eq. 18: w = N(Psi) dPsi
            w = (dpsi[0] + math.sin(b) * dpsi[2],
                 math.cos(a) * dpsi[1] - math.sin(a) * math.cos(b) * dpsi[2],
                 math.sin(a) * dpsi[1] + math.cos(a) * math.cos(b) * dpsi[2])
            f.write(",".join("%.17g" % v for v in [t] + c + [x * d for x in e] + dd + [x * d for x in w]) + "\n")


if __name__ == "__main__":
    main()
