"""A packing in ParaView, from a `wetsim export --format vtk` folder: the last frame, disks as
spheres of their radius coloured by species, capillary bridges as red lines (those across the
periodic boundary left out). Run with ParaView's Python, under a virtual display if there is
none:

    xvfb-run -a pvpython docs/examples/render_packing.py EXPORT_DIR OUT.png
"""
import sys

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, PVDReader,
                             SaveScreenshot, Show, Threshold)

export, out = sys.argv[1:3]
reader = PVDReader(FileName=f"{export}/packing.pvd")
reader.UpdatePipeline(reader.TimestepValues[-1] if reader.TimestepValues else 0)
view = CreateView("RenderView")
view.ViewSize = [600, 600]
view.UseColorPaletteForBackground = 0  # ParaView 5.10 and later: else the palette wins
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
view.ViewTime = reader.TimestepValues[-1] if reader.TimestepValues else 0


def cells(source, array, value):
    t = Threshold(Input=source)
    t.Scalars = ["CELLS", array]
    t.LowerThreshold = value
    t.UpperThreshold = value
    return t


disks = Show(cells(reader, "cell_kind", 0), view)
disks.SetRepresentationType("Point Gaussian")
disks.ShaderPreset = "Sphere"
disks.ScaleByArray = 1
disks.SetScaleArray = ["POINTS", "radius"]
disks.UseScaleFunction = 0  # the radius itself, not through a transfer function
disks.GaussianRadius = 1.0
ColorBy(disks, ("POINTS", "species"))
lut = GetColorTransferFunction("species")
lut.RGBPoints = [0, 0.62, 0.79, 0.88, 1, 0.19, 0.51, 0.74]
bridges = Show(cells(cells(reader, "cell_kind", 1), "wraps", 0), view)
bridges.SetRepresentationType("Wireframe")
ColorBy(bridges, None)
bridges.AmbientColor = bridges.DiffuseColor = [0.8, 0.08, 0.15]
bridges.LineWidth = 2.0
view.ResetCamera()
view.CameraParallelProjection = 1
SaveScreenshot(out, view, ImageResolution=[600, 600])
print(f"render_packing: {out}")
