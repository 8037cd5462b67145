"""flexmb.run, Scenario stepping and forward dynamics from Python against the CLI, bit for bit."""
import subprocess

import numpy as np

import flexmb
from conftest import ROOT, read_csv_exact, same_bits

V2 = ROOT / "models" / "scenarios" / "V2.yaml"
MODEL = ROOT / "models" / "post_impact_rigid.yaml"


def test_run_v2_equals_cli(run_cli):
    _, (names, ref) = run_cli(V2)
    r = flexmb.run(str(V2))
    assert list(r.names) == names
    for n in names:
        assert isinstance(r[n], np.ndarray) and same_bits(r[n], ref[n]), n
    assert r.summary["completed"] is True and r.kind == "run"
    assert len(r["theta1"]) == 2001
    rec = r.table()
    assert same_bits(rec["theta1"], ref["theta1"])


def test_run_overrides_equal_cli_set(run_cli):
    _, (names, ref) = run_cli(V2, "--set", "t_final=1.5", "--set", "inputs.H5=2.5")
    r = flexmb.run(V2, overrides={"t_final": 1.5, "inputs.H5": 2.5})
    assert list(r.names) == names and all(same_bits(r[n], ref[n]) for n in names)
    assert r.summary["t_end_s"] == 1.5


def test_mission_equals_cli(run_cli):
    scen = ROOT / "models" / "scenarios" / "berthing_fast.yaml"
    _, (names, ref) = run_cli(scen)
    r = flexmb.run(scen)
    assert r.kind == "mission" and list(r.names) == names
    for n in names:
        assert same_bits(r[n], ref[n]), n
    assert "max_tip_deflection_m" in r.summary


def test_capture_equals_cli(run_cli):
    scen = ROOT / "models" / "scenarios" / "capture.yaml"
    _, (names, ref) = run_cli(scen)
    r = flexmb.run(scen)
    assert r.kind == "capture" and list(r.names) == names
    for n in names:
        assert same_bits(r[n], ref[n]), n


def test_v2_stepped_from_python_equals_cli(run_cli):
    """The run's own loop from Python: the scenario's data and integrator, advanced to k dt."""
    _, (names, ref) = run_cli(V2)
    sc = flexmb.Scenario(str(V2))
    data, stepper, model = sc.data(), sc.stepper(), sc.model
    n = round(sc.t_final / sc.dt)
    states = np.empty((n + 1, model.nstate))
    states[0] = data.state
    for k in range(1, n + 1):
        data.advance(stepper, sc.t_final if k == n else k * sc.dt)
        states[k] = data.state
    for j, name in enumerate(model.state_names):
        if name in ref:
            assert same_bits(states[:, j], ref[name]), name
    assert same_bits(ref["t"][-1:], [data.t])


def test_accelerations_equal_cli_eval(cli, run_cli, tmp_path):
    """data.forward() on the states of the V2 CSV (with its torques) against `flexmb eval`."""
    csv_path, (names, ref) = run_cli(V2)
    out = subprocess.run([cli, "eval", str(MODEL), str(csv_path)], check=True,
                         capture_output=True, text=True).stdout
    (tmp_path / "acc.csv").write_text(out)
    acc_names, acc = read_csv_exact(tmp_path / "acc.csv")
    model = flexmb.Model.load(str(MODEL))
    data = flexmb.Data(model)
    assert acc_names == ["dd" + c for c in model.coords]
    rows = len(ref["t"])
    tau_cols = [(model.find_coord(n[4:]), n) for n in names if n.startswith("tau_")]
    qdd = np.empty((rows, model.ny))
    for r in range(rows):
        data.q = [ref[n][r] for n in model.q_names]
        data.qd = [ref[n][r] for n in model.qd_names]
        data.t = ref["t"][r]
        tau = np.zeros(model.ny)
        for i, n in tau_cols:
            tau[i] = ref[n][r]
        qdd[r] = data.forward(tau=tau)
    for i, c in enumerate(model.coords):
        assert same_bits(qdd[:, i], acc["dd" + c]), c


def test_mass_matrix_solves_forward():
    model = flexmb.Model.load(str(MODEL))
    data = flexmb.Data(model)
    rng = np.random.default_rng(1)
    data.q = rng.uniform(-0.5, 0.5, model.nq)
    data.qd = rng.uniform(-0.1, 0.1, model.ny)
    Z, zbar = data.mass_matrix(rhs=True)
    qdd = data.forward()
    assert np.allclose(Z, Z.T, rtol=0, atol=1e-9 * abs(Z).max())
    assert np.all(np.linalg.eigvalsh(Z) > 0)
    assert np.allclose(Z @ qdd, zbar, rtol=0, atol=1e-9 * abs(zbar).max())


def test_from_urdf_equals_model_file():
    urdf = ROOT / "tests" / "data" / "urdf" / "arm.urdf"
    a = flexmb.Model.from_urdf(str(urdf), parent="B0", xyz=(0.9, 1.1, 0), rpy=(0, 0, 0.3))
    b = flexmb.Model.load(str(ROOT / "tests" / "data" / "urdf" / "arm_model.yaml"))
    assert a.coords == b.coords and a.info()["hinges"] == b.info()["hinges"]
    da, db = flexmb.Data(a), flexmb.Data(b)
    rng = np.random.default_rng(2)
    da.q = db.q = rng.uniform(-1, 1, a.nq)
    da.qd = db.qd = rng.uniform(-1, 1, a.ny)
    assert same_bits(da.forward(), db.forward())


def test_example_pd_loop(cli):
    """examples/python/pd_loop.py (the closed loop of docs/python.md) runs and checks itself."""
    import sys

    out = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "pd_loop.py"), cli],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "equal to the CLI's CSV" in out.stdout
