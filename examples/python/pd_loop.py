#!/usr/bin/env python3
"""A closed loop in Python on flexmb: the PD controller of docs/missions.md on theta1 of the
post-impact robot (free-floating base), against the same plant driven open loop by V2's
scenario, and the V2 run itself compared with the CLI's CSV.
    PYTHONPATH=build/python python3 examples/python/pd_loop.py [build/flexmb]
"""
import pathlib
import subprocess
import sys
import tempfile

import flexmb
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]


def pd_loop(t_final=10.0, dt=0.01):
    model = flexmb.Model.load(str(ROOT / "models" / "post_impact_rigid.yaml"))
    data = flexmb.Data(model)                 # state zero: the robot at rest, theta1 = 0
    i = model.find_coord("theta1")            # its rate index (into qd, tau)
    iq = model.q_names.index("theta1")        # its position index (into q; = i here)
    tau = np.zeros(model.ny)

    def controller(t, q, qd):                 # called at every evaluation (4 per Gill step)
        tau[i] = 50 * (0.3 - q[iq]) - 20 * qd[i]
        return tau

    data.set_input(controller)
    stepper = flexmb.Stepper("gill")
    t, theta1 = [data.t], [data.q[iq]]
    for _ in range(round(t_final / dt)):
        data.step(stepper, dt)
        t.append(data.t)
        theta1.append(data.q[iq])              # data.q is a view on the C state
    out = data.outputs()
    return np.array(t), np.array(theta1), out


def main():
    t, theta1, out = pd_loop()
    print("PD loop: theta1 %.3f -> %.6f rad at t = %.1f s; base turned by %.2e rad, "
          "momentum %.1e kg m/s" % (theta1[0], theta1[-1], t[-1],
                                   abs(out["base_euler"]).max(), abs(out["momentum"]).max()))
    cli = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "flexmb")
    scen = str(ROOT / "models" / "scenarios" / "V2.yaml")
    r = flexmb.run(scen)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([cli, "run", scen, "-o", tmp + "/V2.csv", "-q"], check=True)
        ref = flexmb.read_csv(tmp + "/V2.csv")
    same = all(np.array_equal(r[n], ref[n]) for n in ref.names)
    print("V2 through Python: %d rows x %d columns, %s the CLI's CSV"
          % (len(r["t"]), len(r.names), "equal to" if same else "DIFFERENT from"))
    return 0 if same and abs(theta1[-1] - 0.3) < 0.01 else 1


if __name__ == "__main__":
    sys.exit(main())
