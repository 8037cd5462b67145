#!/usr/bin/python3
"""The VTK output read by VTK's own reader (VTK's Python module, from python3-paraview or
python3-vtk9): every file of a V3 run and of the
capture opens; point and cell counts equal the meshes' (the FE grids of the modal files, the
shapes' tessellations); the deformed B2 tip in the files equals the CSV's tip2_y to 1e-12;
the .pvd times equal the CSV's; the target centroid C'10 plotted in Figs. 25/29
(tools/mission_target.py) equals the centre of B10p's bus box that the compiler welds to B10.

  test_vtk_output.py FLEXMB SOURCE_DIR WORK_DIR        exit 77 (skipped) without VTK's Python module
"""
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy as v2n
except ImportError:
    print("skipped: no VTK Python module (python3-paraview or python3-vtk9) or no numpy")
    sys.exit(77)

FLEXMB, SRC, WORK = sys.argv[1:4]
FAIL = []


def check(cond, what):
    if not cond:
        FAIL.append(what)
        print("FAIL:", what)


def run(*args):
    subprocess.run([FLEXMB] + list(args), check=True, stdout=subprocess.DEVNULL)


def pvd(path):
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), int(d.get("part")), os.path.join(os.path.dirname(path), d.get("file")))
            for d in root.iter("DataSet")]


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, "read " + path)
    return r.GetOutput()


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def grid_counts(modal):
    """Nodes and quadrilaterals of a plate's structured grid, from the modal file's nodes."""
    import yaml
    with open(modal) as f:
        doc = yaml.safe_load(f)
    nodes = np.array([n[:3] if isinstance(n, list) else n["pos"] for n in doc["nodes"]], float)
    nx = len(np.unique(np.round(nodes[:, 0], 9)))
    nz = len(np.unique(np.round(nodes[:, 2], 9)))
    return len(nodes), (nx - 1) * (nz - 1)


def check_v3():
    d = os.path.join(WORK, "v3")
    csvp = os.path.join(WORK, "V3.csv")
    K, S = 40, 3.0
    run("run", os.path.join(SRC, "models/scenarios/V3.yaml"), "-o", csvp, "-q", "--vtk", d,
        "--vtk-every", str(K), "--vtk-deform-scale", str(S))
    tab = rows(csvp)
    sets = pvd(os.path.join(d, "scene.pvd"))
    times = [t for t, p, _ in sets if p == 0]
    want = [float(r["t"]) for r in tab[::K]]
    check(times == want, "V3: .pvd times equal the CSV's every %d-th row (%d frames)" % (K, len(want)))
    # mesh: 4 wings (FE grids) + the rigid bodies' shapes (the model's geometry; a body
    # without any: its display box of 8 points, 6 quads)
    rn, rq = grid_counts(os.path.join(SRC, "models/wings/robot_wing.fmbmodal.yaml"))
    tn, tq = grid_counts(os.path.join(SRC, "models/wings/target_wing.fmbmodal.yaml"))
    sp, sc = model_shape_counts(os.path.join(SRC, "models/post_impact_flex.yaml"))
    npts, ncell = 2 * rn + 2 * tn + sp, 2 * rq + 2 * tq + sc
    worst = 0.0
    for (t, part, f), r in zip([s for s in sets if s[1] == 0], tab[::K]):
        pd = read(f)
        check(pd.GetNumberOfPoints() == npts and pd.GetNumberOfCells() == ncell,
              "V3 %s: %d points, %d cells (want %d, %d)" % (f, pd.GetNumberOfPoints(), pd.GetNumberOfCells(), npts, ncell))
        # no elements table in the paper's wings: no lines and no kind array, the files as before
        check(pd.GetNumberOfLines() == 0 and pd.GetCellData().GetArray("kind") is None,
              "V3 %s: no lines, no kind array (no body has an elements table)" % f)
        fd = pd.GetFieldData()
        check(v2n(fd.GetArray("deform_scale"))[0] == S, "deform_scale in the field data")
        names = fd.GetAbstractArray("body_names")
        b2 = [names.GetValue(i) for i in range(names.GetNumberOfValues())].index("B2")
        P = v2n(pd.GetPoints().GetData())
        body = v2n(pd.GetPointData().GetArray("body"))
        pos = v2n(fd.GetArray("body_position"))[b2]
        R = v2n(fd.GetArray("body_rotation")).reshape(-1, 3, 3)[b2]
        loc = (P[body == b2] - pos) @ R  # A^T (x - r): s_k0 + S Phi_k a
        tip = np.argmin(np.abs(loc[:, 0]) + np.abs(loc[:, 2] - 8.88))  # the node (0, 0, L)
        worst = max(worst, abs(loc[tip, 1] / S - float(r["tip2_y"])))
    check(worst <= 1e-12, "V3: B2 tip in the files vs tip2_y: %.3g m (<= 1e-12)" % worst)
    for t, part, f in sets:
        if part == 1:
            read(f)
    print("V3: %d frames, %d points, %d cells per bodies file; tip error %.3g m" % (len(times), npts, ncell, worst))


def shape_counts(kind):
    """Points and polygons of a tessellated shape (32 segments, 12 latitude bands)."""
    return {"box": (8, 6), "capsule": (12 * 32 + 2, 13 * 32), "sphere": (11 * 32 + 2, 12 * 32),
            "cone": (64, 32 + 2), "cylinder": (64, 32 + 2)}[kind]


def model_bodies(path):
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)["bodies"]


def model_shape_counts(path, only=None):
    """Points and polygons of the rigid bodies of a model file (or of body `only`): each
    geometry entry's tessellation, a body without geometry its display box."""
    npts = ncell = 0
    for b in model_bodies(path):
        if "flexible" in b or (only and b["name"] != only):
            continue
        for g in b.get("geometry", [{"shape": "box"}]):
            p, c = shape_counts(g["shape"])
            npts, ncell = npts + p, ncell + c
    return npts, ncell


def check_capture():
    import yaml
    d = os.path.join(WORK, "cap")
    csvp = os.path.join(WORK, "capture.csv")
    K = 25
    run("capture", os.path.join(SRC, "models/scenarios/capture.yaml"), "-o", csvp, "-q", "--vtk", d, "--vtk-every", str(K))
    tab = rows(csvp)
    sets = pvd(os.path.join(d, "scene.pvd"))
    times = [t for t, p, _ in sets if p == 0]
    want = [float(r["t"]) for r in tab[::K]]
    check(times == want, "capture: .pvd times equal the CSV's every %d-th row" % K)
    with open(os.path.join(SRC, "models/scenarios/capture.yaml")) as f:
        geo = yaml.safe_load(f)["geometry"]
    rn, rq = grid_counts(os.path.join(SRC, "models/wings/robot_wing.fmbmodal.yaml"))
    tn, tq = grid_counts(os.path.join(SRC, "models/wings/target_wing.fmbmodal.yaml"))
    npts, ncell = 2 * rn + 2 * tn, 2 * rq + 2 * tq
    for g in geo:
        if g["body"] in ("B2", "B3", "B11", "B12"):
            continue  # flexible: the FE surface is drawn
        p, c = shape_counts(g["shape"])
        npts, ncell = npts + p, ncell + c
    contacts = 0
    for t, part, f in sets:
        pd = read(f)
        if part == 0:
            check(pd.GetNumberOfPoints() == npts and pd.GetNumberOfCells() == ncell,
                  "capture %s: %d points, %d cells (want %d, %d)" % (f, pd.GetNumberOfPoints(), pd.GetNumberOfCells(), npts, ncell))
        else:
            kind = v2n(pd.GetCellData().GetArray("kind"))
            check((kind == 1).sum() == 3, "capture %s: the grasp frame's three axes" % f)
            contacts += int((kind == 5).sum())
    phases = [float(r["phase"]) for r in tab[::K]]
    check(contacts == sum(1 for p in phases if p == 1), "capture: a contact point in each contact frame (%d)" % contacts)
    print("capture: %d frames, %d points, %d cells per bodies file, %d contact frames" % (len(times), npts, ncell, contacts))


def check_target_centroid():
    """Figs. 25/29: mission_target.py's C'10 from the CSV's task frame vs the centre of B10p's
    bus box (the compiler's weld of the model file) in `flexmb vtk` files of the same CSV."""
    csvp = os.path.join(WORK, "berthing_fast.csv")
    run("run", os.path.join(SRC, "models/scenarios/berthing_fast.yaml"), "-o", csvp, "-q")
    dat = os.path.join(WORK, "target_fast.dat")
    subprocess.run([sys.executable, os.path.join(SRC, "tools/mission_target.py"), csvp, dat], check=True)
    K = 500
    d = os.path.join(WORK, "bf")
    run("vtk", os.path.join(SRC, "models/post_impact_flex.yaml"), csvp, "-o", d, "--every", str(K))
    plotted = np.loadtxt(dat, delimiter=",", skiprows=1)[::K, 1:4]
    # B10p's bus: its first shape, a box centred at its centroid; B10p's shapes come after
    # B10's in the welded body (spec order), so the box starts this many points from the end
    model = os.path.join(SRC, "models/post_impact_flex.yaml")
    g0 = [b for b in model_bodies(model) if b["name"] == "B10p"][0].get("geometry", [{"shape": "box"}])[0]
    check(g0["shape"] == "box" and not any(g0.get("pos", [0, 0, 0])), "B10p's first shape is a box at C'10")
    tail = model_shape_counts(model, "B10p")[0]
    box = slice(-tail, -tail + 8 if tail > 8 else None)
    worst = 0.0
    for k, (t, part, f) in enumerate([s for s in pvd(os.path.join(d, "scene.pvd")) if s[1] == 0]):
        pd = read(f)
        names = pd.GetFieldData().GetAbstractArray("body_names")
        b10 = [names.GetValue(i) for i in range(names.GetNumberOfValues())].index("B10")
        P = v2n(pd.GetPoints().GetData())[v2n(pd.GetPointData().GetArray("body")) == b10]
        centre = P[box].mean(axis=0)
        worst = max(worst, float(np.abs(centre - plotted[k]).max()))
    check(np.abs(plotted[0] - [5.84, 5.58, 0.29]).max() < 0.01, "C'10 starts near [5.84, 5.58, 0.29] m: %s" % plotted[0])
    check(worst < 1e-9, "Fig. 25 C'10 vs the welded B10p bus box centre: %.3g m" % worst)
    print("Fig. 25: C'10(0) = %s m, plotted vs welded box centre %.3g m" % (plotted[0], worst))


os.makedirs(WORK, exist_ok=True)
check_v3()
check_capture()
check_target_centroid()
sys.exit(1 if FAIL else 0)
