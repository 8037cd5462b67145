"""ParaView (pvpython) loads a flexmb .pvd and renders a frame: pv_render.py SCENE.pvd OUT.png"""
import sys

from paraview.simple import GetActiveViewOrCreate, PVDReader, Render, ResetCamera, SaveScreenshot, Show

r = PVDReader(FileName=sys.argv[1])
times = list(r.TimestepValues)
assert len(times) >= 2, times
r.UpdatePipeline(times[-1])
v = GetActiveViewOrCreate("RenderView")
v.ViewTime = times[-1]
Show(r, v)
ResetCamera(v)
Render(v)
SaveScreenshot(sys.argv[2], v, ImageResolution=[480, 320])
info = r.GetDataInformation()
print("pvpython: %d times, %d points at t = %g" % (len(times), info.GetNumberOfPoints(), times[-1]))
assert info.GetNumberOfPoints() > 1000
