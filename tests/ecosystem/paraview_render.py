# pvpython --force-offscreen-rendering paraview_render.py SNAPSHOTS.xmf OUT.png
# Renders the last step of a run (ParaView's Xdmf3ReaderS) as points coloured by p into OUT.png,
# then reads the picture back: it must hold many colours (a colour map over the particles), not
# a blank or single-colour image. Exit 0 when it does, 1 otherwise.
import os
import sys

import numpy as np
from paraview.simple import (ColorBy, GetActiveViewOrCreate, Render, ResetCamera, SaveScreenshot,
                             Show, Xdmf3ReaderS)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

xmf, png = sys.argv[1], sys.argv[2]
r = Xdmf3ReaderS(FileName=[xmf])
t_last = list(r.TimestepValues)[-1]
view = GetActiveViewOrCreate("RenderView")
view.ViewTime = t_last
view.ViewSize = [640, 640]
display = Show(r, view)
display.SetRepresentationType("Points")
display.PointSize = 4
ColorBy(display, ("POINTS", "p"))
display.RescaleTransferFunctionToDataRange(True, False)
ResetCamera(view)
Render(view)
SaveScreenshot(png, view, ImageResolution=[640, 640])

reader = vtkPNGReader()
reader.SetFileName(png)
reader.Update()
image = reader.GetOutput()
pixels = vtk_to_numpy(image.GetPointData().GetScalars())
colours = len(np.unique(pixels.reshape(-1, image.GetNumberOfScalarComponents())[:, :3], axis=0))
ok = os.path.getsize(png) > 0 and colours > 16
print(f"{'ok  ' if ok else 'FAIL'} {png} at t = {t_last}: {colours} distinct colours")
# Leave without ParaView's teardown: under Xvfb, Debian's 5.11 fails its GLX context at exit
# (GLXBadContext) after the picture is written and checked.
sys.stdout.flush()
os._exit(0 if ok else 1)
