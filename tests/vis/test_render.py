#!/usr/bin/python3
"""tools/render.py renders a capture frame offscreen: the picture is not empty and the whole
system lies within it (pixel statistics against the background's vertical gradient).

  test_render.py FLEXMB SOURCE_DIR WORK_DIR     exit 77 (skipped) without VTK, xvfb or a display
"""
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:
    print("skipped: no VTK Python module (python3-paraview or python3-vtk9)")
    sys.exit(77)
if not os.environ.get("DISPLAY") and not shutil.which("Xvfb"):
    print("skipped: no display and no Xvfb")
    sys.exit(77)

FLEXMB, SRC, WORK = sys.argv[1:4]
os.makedirs(WORK, exist_ok=True)
d = os.path.join(WORK, "cap")
subprocess.run([FLEXMB, "capture", os.path.join(SRC, "models/scenarios/capture.yaml"), "-o",
                os.path.join(WORK, "capture.csv"), "-q", "--t-final", "2", "--vtk", d, "--vtk-every", "25"],
               check=True)
png = os.path.join(WORK, "frame.png")
subprocess.run([sys.executable, os.path.join(SRC, "tools/render.py"), os.path.join(d, "scene.pvd"), "-o", png,
                "--size", "640x400", "--no-annotations"], check=True)
r = vtk.vtkPNGReader()
r.SetFileName(png)
r.Update()
w, h, _ = r.GetOutput().GetDimensions()
img = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)
bg = img[:, :1, :]  # the gradient is vertical: each row's background is its first pixel
fg = np.abs(img - bg).max(axis=2) > 12
frac = fg.mean()
ys, xs = np.nonzero(fg)
print("image %dx%d: %.1f %% of the pixels show the scene; its box x %d..%d, y %d..%d" %
      (w, h, 100 * frac, xs.min(), xs.max(), ys.min(), ys.max()))
ok = frac > 0.03 and xs.min() > 2 and ys.min() > 2 and xs.max() < w - 3 and ys.max() < h - 3
ok = ok and (xs.max() - xs.min()) > 0.3 * w  # the scene fills the picture, not a speck
# the robot base (gold) is in the picture
gold = (img[:, :, 0] > 120) & (img[:, :, 0] - img[:, :, 2] > 60)
print("gold (robot base) pixels: %d" % gold.sum())
ok = ok and gold.sum() > 100
sys.exit(0 if ok else 1)
