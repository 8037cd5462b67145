#!/usr/bin/env python3
"""The cost of stepping flexmb from Python (docs/python.md, "Speed"): one data.step() call per
step against the same steps taken inside one C call (data.step(stepper, dt, n=N)), on a
scenario's plant (default V2: its inputs evaluated in C), and the cost of a Python controller
callback (the PD controller of docs/missions.md, called at each of Gill's 4 evaluations).
The best of 25 batches of 500 steps, in microseconds per step.
    PYTHONPATH=build/python python3 tools/bench_python.py [SCENARIO.yaml] [--json]
"""
import json
import pathlib
import sys
import time

import flexmb  # first: it finds the build's NumPy for an interpreter without one

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def best_us(fn, n, reset, batches=25):
    times = []
    for _ in range(batches):
        reset()  # every batch from the scenario's initial state (a long run would drift away)
        t0 = time.perf_counter()
        fn(n)
        times.append((time.perf_counter() - t0) / n * 1e6)
    return min(times)  # the least disturbed batch (a shared machine: timeit's rule)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    scen = args[0] if args else str(ROOT / "models" / "scenarios" / "V2.yaml")
    sc = flexmb.Scenario(scen)
    data, stepper, dt, n = sc.data(), sc.stepper(), sc.dt, 500

    def c_loop(k):
        data.step(stepper, dt, n=k)  # k steps in one call: the C step

    def py_loop(k):
        step = data.step
        for _ in range(k):
            step(stepper, dt)  # one Python call per step

    model = sc.model
    i, iq = model.find_coord("theta1"), model.q_names.index("theta1")
    tau = np.zeros(model.ny)

    def pd(t, q, qd):
        tau[i] = 50 * (0.3 - q[iq]) - 20 * qd[i]
        return tau

    def reset():
        data.state, data.t = sc.state0, 0.0

    c_loop(200)  # warm-up
    res = {"scenario": pathlib.Path(scen).stem, "c_step_us": best_us(c_loop, n, reset),
           "python_step_us": best_us(py_loop, n, reset)}
    data.set_input(pd)
    res["python_step_pd_callback_us"] = best_us(py_loop, n, reset)
    res["c_loop_pd_callback_us"] = best_us(c_loop, n, reset)
    res["step_overhead_ratio"] = res["python_step_us"] / res["c_step_us"]
    res["callback_us_per_call"] = (res["c_loop_pd_callback_us"] - res["c_step_us"]) / 4
    if "--json" in sys.argv:
        print(json.dumps(res, indent=1))
        return
    print("%s: C step %.2f us; one data.step() from Python %.2f us (x%.3f, +%.2f us)"
          % (res["scenario"], res["c_step_us"], res["python_step_us"],
             res["step_overhead_ratio"], res["python_step_us"] - res["c_step_us"]))
    print("with a Python PD controller: %.2f us per step from Python, %.2f us per step in one "
          "call; %.2f us per callback (4 per Gill step)"
          % (res["python_step_pd_callback_us"], res["c_loop_pd_callback_us"],
             res["callback_us_per_call"]))


if __name__ == "__main__":
    main()
