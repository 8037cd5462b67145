"""The Python API: views on the C state, errors with locations, controllers, reference counts,
threads."""
import errno
import gc
import subprocess
import sys
import threading

import numpy as np
import pytest

import flexmb
from conftest import ROOT, same_bits

V2 = ROOT / "models" / "scenarios" / "V2.yaml"
MODEL = ROOT / "models" / "post_impact_rigid.yaml"


def pd(model, target=0.3, kp=50.0, kd=20.0):
    """The PD controller of docs/missions.md on theta1: tau = kp (target - q) - kd qd."""
    i = model.find_coord("theta1")
    iq = model.q_names.index("theta1")

    def ctl(t, q, qd):
        tau = np.zeros(model.ny)
        tau[i] = kp * (target - q[iq]) - kd * qd[i]
        return tau

    return ctl


def test_views_alias_the_c_state():
    model = flexmb.Model.load(str(MODEL))
    data = flexmb.Data(model)
    q, qd, state = data.q, data.qd, data.state
    assert q.shape == (model.nq,) and qd.shape == (model.ny,) and state.shape == (model.nstate,)
    assert q.ctypes.data == state.ctypes.data
    assert qd.ctypes.data == state.ctypes.data + 8 * model.nq
    q[model.q_names.index("theta1")] = 0.25  # a write through the view is the C state
    assert data.state[model.q_names.index("theta1")] == 0.25
    data.set_input(pd(model))
    data.step(flexmb.Stepper("rk4"), 0.01, n=5)  # the C step moves what the old views show
    assert q[model.q_names.index("theta1")] != 0.25
    assert same_bits(q, data.state[: model.nq]) and same_bits(qd, data.state[model.nq : model.nq + model.ny])
    del data
    gc.collect()
    assert q.base is not None and float(q.sum()) == float(q.sum())  # the view keeps the data


def test_ctrl_is_held_and_added_to_the_inputs():
    """data.ctrl (the C control buffer, a view) acts as the input callback's same torque does,
    bit for bit, held over every step; both together add."""
    model = flexmb.Model.load(str(MODEL))
    i = model.find_coord("theta1")
    by_ctrl, by_input, both = flexmb.Data(model), flexmb.Data(model), flexmb.Data(model)
    assert by_ctrl.ctrl.shape == (model.ny,) and not by_ctrl.ctrl.any()
    assert by_ctrl.ctrl_wrench.shape == (6 * model.nbody,)

    def const(t, q, qd):
        tau = np.zeros(model.ny)
        tau[i] = 2.0
        return tau

    by_ctrl.ctrl[i] = 2.0
    by_input.set_input(const)
    both.set_input(const)
    both.ctrl[i] = 2.0
    for d in (by_ctrl, by_input, both):
        d.step(flexmb.Stepper("gill"), 0.01, n=50)
    assert same_bits(by_ctrl.state, by_input.state)
    assert not same_bits(both.state, by_input.state)


def test_quaternion_views_nq_differs_from_ny():
    sc = flexmb.Scenario(str(V2), overrides=["model.hinges.H1.attitude=quaternion"])
    model = sc.model
    assert model.nq == model.ny + 1
    assert model.q_names[3:7] == ("quat1_w", "quat1_x", "quat1_y", "quat1_z")
    assert model.qd_names[3:6] == ("omega1_x", "omega1_y", "omega1_z")
    data = sc.data()
    assert len(data.q) == model.nq and len(data.qd) == model.ny
    assert data.qd.ctypes.data == data.q.ctypes.data + 8 * model.nq
    assert data.q[3] == 1.0  # the identity quaternion of a zero base attitude
    stepper = sc.stepper()
    for k in range(1, 51):
        data.advance(stepper, k * sc.dt)
    assert abs(np.linalg.norm(data.q[3:7]) - 1) < 1e-15
    assert len(data.forward()) == model.ny


def test_errors_raise_with_locations(tmp_path):
    with pytest.raises(flexmb.InputError) as e:
        flexmb.run(V2, overrides={"dtt": 0.01})
    assert e.value.field == "--set dtt=0.01" and "did you mean 'dt'" in str(e.value)
    bad = tmp_path / "bad.yaml"
    text = MODEL.read_text().replace("mass: 1500", "mass: -1500", 1)
    assert text != MODEL.read_text()
    bad.write_text(text)
    with pytest.raises(flexmb.InputError) as e:
        flexmb.Model.load(str(bad))
    assert e.value.file == str(bad) and e.value.line > 0 and e.value.field
    lines = text.splitlines()
    assert "mass: -1500" in lines[e.value.line - 1] or e.value.field.startswith("B")
    with pytest.raises(flexmb.InputError) as e:
        flexmb.Stepper("gil")
    assert e.value.field == "method" and "rk4" in str(e.value)
    # a file that cannot be read is a FileError (an OSError with errno), as the CLI's exit 4
    with pytest.raises(flexmb.FileError) as e:
        flexmb.Model.load(str(tmp_path / "missing.yaml"))
    assert e.value.file.endswith("missing.yaml") and e.value.errno == errno.ENOENT
    assert e.value.status == "I/O error" and "No such file or directory" in str(e.value)
    with pytest.raises(flexmb.FileError) as e:
        flexmb.run(str(tmp_path / "missing.yaml"))
    assert e.value.errno == errno.ENOENT
    with pytest.raises(flexmb.FileError) as e:
        flexmb.Model.load(str(tmp_path))
    assert e.value.errno == errno.EISDIR
    with pytest.raises(flexmb.FileError) as e:
        flexmb.Model.from_urdf(str(tmp_path / "missing.urdf"))
    assert e.value.errno == errno.ENOENT and "No such file or directory" in str(e.value)
    # a model file naming a modal file that is not there: the modal file's errno
    broken = tmp_path / "broken.yaml"
    broken.write_text(
        "format: flexmb-model\nversion: 1\nbodies:\n  - name: B2\n"
        "    flexible: {modal: nothere.fmbmodal.yaml}\n"
        "hinges: [{name: H2, type: revolute, parent: B0, child: B2}]\n"
    )
    with pytest.raises(flexmb.FileError) as e:
        flexmb.Model.load(str(broken))
    assert e.value.errno == errno.ENOENT and "nothere.fmbmodal.yaml" in str(e.value)
    assert issubclass(flexmb.FileError, OSError)
    assert issubclass(flexmb.InputError, ValueError) and issubclass(flexmb.NumericError, ArithmeticError)


def test_callback_exception_is_a_numeric_error():
    model = flexmb.Model.load(str(MODEL))
    data = flexmb.Data(model)
    calls = []

    def ctl(t, q, qd):
        calls.append(t)
        if t > 0.05:
            raise ZeroDivisionError("controller broke")
        return np.zeros(model.ny)

    data.set_input(ctl)
    stepper = flexmb.Stepper("gill")
    with pytest.raises(flexmb.NumericError) as e:
        data.step(stepper, 0.01, n=100)
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert e.value.field == "inputs" and 0.05 < e.value.time <= 0.06  # a stage of step 6
    assert abs(data.t - 0.05) < 1e-12  # the last good state is kept
    data.set_input(lambda t, q, qd: np.zeros(3))  # a wrong size
    with pytest.raises(flexmb.NumericError) as e:
        data.step(stepper, 0.01)
    assert isinstance(e.value.__cause__, ValueError) and "17" in str(e.value.__cause__)
    data.set_input(lambda t, q, qd: "x")
    with pytest.raises(flexmb.NumericError):
        data.forward()


def test_python_controller_closes_the_loop():
    model = flexmb.Model.load(str(MODEL))
    data = flexmb.Data(model)
    it = model.q_names.index("theta1")
    stepper = flexmb.Stepper("gill")
    data.step(stepper, 0.01, n=100)
    assert data.q[it] == 0.0  # no input: nothing moves
    data.set_input(pd(model))
    theta = [data.q[it]]
    for _ in range(1000):
        data.step(stepper, 0.01)
        theta.append(data.q[it])
    assert max(abs(th - 0.3) for th in theta[-200:]) < 0.01  # settled at the target
    out = data.outputs()
    assert out["work_input"] > 0 and np.all(np.isfinite(out["body_pos"]))
    assert abs(out["base_euler"]).max() > 1e-4  # free-floating: the base turns in reaction
    # ... while the momentum stays zero up to the integrator's error, which falls as dt^4
    # (Gill): halving the step cuts it by about 16
    half = flexmb.Data(model)
    half.set_input(pd(model))
    half.step(flexmb.Stepper("gill"), 0.005, n=2000)
    p_half = np.linalg.norm(half.outputs()["momentum"])
    full = flexmb.Data(model)
    full.set_input(pd(model))
    full.step(flexmb.Stepper("gill"), 0.01, n=1000)
    p_full = np.linalg.norm(full.outputs()["momentum"])
    assert p_half < p_full / 8, (p_half, p_full)


LEAK_CHECK = r"""
import gc, sys, tracemalloc
import numpy as np
import flexmb
model = flexmb.Model.load(sys.argv[1])
data = flexmb.Data(model)
i = model.find_coord("theta1")
def ctl(t, q, qd):
    tau = np.zeros(model.ny)
    tau[i] = 50 * (0.3 - q[i]) - 20 * qd[i]
    return tau
data.set_input(ctl)
stepper = flexmb.Stepper("gill")
def counts():
    return [sys.getrefcount(o) for o in (model, data, ctl, stepper)]
refs = counts()
tracemalloc.start()
def steps(n):
    for _ in range(n):
        data.step(stepper, 0.001)
        q, qd = data.q, data.qd
        data.outputs()
        data.forward()
steps(2000)  # warm-up: the allocators' one-time caches fill
gc.collect()
before = tracemalloc.get_traced_memory()[0]
steps(10000)
gc.collect()
print(tracemalloc.get_traced_memory()[0] - before, counts() == refs)
"""


def test_no_reference_leaks_over_10000_steps():
    """10,000 steps (40,000 controller calls), views, outputs and forward in a fresh
    interpreter: reference counts unchanged and the traced memory does not grow."""
    out = subprocess.run([sys.executable, "-c", LEAK_CHECK, str(MODEL)], check=True,
                         capture_output=True, text=True).stdout.split()
    assert out[1] == "True", "reference counts changed"
    assert int(out[0]) < 4096, "traced memory grew by %s bytes" % out[0]


def test_two_data_on_one_model_in_two_threads():
    sc = flexmb.Scenario(str(V2))
    model = sc.model
    seq = []
    for target in (0.2, 0.4):
        d = flexmb.Data(model)
        d.step(flexmb.Stepper("gill"), 0.01, n=300)
        seq.append(d.state.copy())
    results = [None, None]

    def work(k):
        d = flexmb.Data(model)
        d.step(flexmb.Stepper("gill"), 0.01, n=300)  # the GIL is released meanwhile
        results[k] = d.state.copy()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert same_bits(results[0], seq[0]) and same_bits(results[1], seq[1])
    # scenario inputs in two threads: each Data has its own run
    outs = [None, None]

    def work2(k):
        d, s = sc.data(), sc.stepper()
        for j in range(1, 201):
            d.advance(s, j * sc.dt)
        outs[k] = d.state.copy()

    threads = [threading.Thread(target=work2, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert same_bits(outs[0], outs[1]) and outs[0][model.q_names.index("theta1")] != 1.0471975511965976


def test_model_info_and_coords():
    model = flexmb.Model.load(str(MODEL))
    info = model.info()
    assert info["ny"] == model.ny == len(model.coords) and info["nbody"] == 12
    assert model.coords[:6] == ("x1", "y1", "z1", "alpha1", "beta1", "gamma1")
    assert [h["type"] for h in info["hinges"]][:2] == ["free", "revolute"]
    assert abs(sum(b["mass"] for b in info["bodies"]) - info["total_mass"]) < 1e-9 * info["total_mass"]
    assert set(flexmb.methods()) >= {"gill", "rk4", "cvode-bdf"}
    d = flexmb.Data(model, {"assembly": "jourdain", "solver": "gauss"})
    d2 = flexmb.Data(model)
    d.q = d2.q = np.linspace(-0.3, 0.3, model.nq)
    assert np.allclose(d.forward(tau=np.ones(model.ny)), d2.forward(tau=np.ones(model.ny)),
                       rtol=0, atol=1e-10)
    with pytest.raises(flexmb.InputError):
        flexmb.Data(model, {"assembly": "fast"})


def test_adaptive_stepper_matches_its_run():
    r = flexmb.run(V2, overrides={"integrator": "cvode-bdf", "t_final": 1.0})
    sc = flexmb.Scenario(str(V2), overrides=["integrator=cvode-bdf", "t_final=1.0"])
    d, s = sc.data(), sc.stepper()
    assert s.method == "cvode-bdf"
    for k in range(1, 101):
        d.advance(s, sc.t_final if k == 100 else k * sc.dt)
    assert same_bits([d.q[model_i(sc, "theta4")]], r["theta4"][-1:])


def model_i(sc, name):
    return sc.model.q_names.index(name)
