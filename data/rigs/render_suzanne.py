"""Renders one frame of the Suzanne rig (data/rigs/suzanne.vtm) with ParaView: the head animated by
its keyframes at t = 0.2 s (turned by 15 degrees, nodding by 11, ears flapped by 19, EarsUp at 0.35,
Inflate at 0.06), painted by its skinning weights (each vertex's colour is sum_j w_j c_j over the
joint colours c_j of the legend), with its posed skeleton as tubes and spheres, beside the bind pose
(t = 0 s).

    ANIMKIT_PLUGIN=<build>/lib/paraview-5.11/plugins/AnimKit/AnimKit.so \
        xvfb-run -a -s '-screen 0 1280x1024x24' pvpython data/rigs/render_suzanne.py [out.png] [time]
"""

import os
import sys

from paraview.simple import (ForceTime, GetActiveViewOrCreate, Glyph, LoadPlugin, OutputPort, ProgrammableFilter,
                             Render, SaveScreenshot, Show, Text, Transform, Tube, XMLMultiBlockDataReader)

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "suzanne_frame.png")
time = float(sys.argv[2]) if len(sys.argv) > 2 else 0.2
LoadPlugin(os.environ["ANIMKIT_PLUGIN"], remote=False, ns=globals())

# Joint colours (RGB 0-1) of the weight paint; the crown and the ear tips own no bone (no weight).
COLOURS = [("neck", (0.95, 0.55, 0.10)), ("head", (0.55, 0.65, 0.80)), ("ear_L", (0.20, 0.70, 0.30)),
           ("ear_R", (0.65, 0.30, 0.75))]
JOINT_INDEX = {"neck": 0, "head": 1, "ear_L": 3, "ear_R": 5}
PAINT = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
pd = self.GetPolyDataInput()
out = self.GetPolyDataOutput()
out.ShallowCopy(pd)
idx = vtk_to_numpy(pd.GetPointData().GetArray("SkinJointIndices"))
w = vtk_to_numpy(pd.GetPointData().GetArray("SkinWeights"))
table = np.zeros((7, 3))
%s
rgb = np.einsum("vk,vkc->vc", w, table[idx])
colours = numpy_to_vtk(np.clip(255 * rgb, 0, 255).astype(np.uint8), deep=1)
colours.SetName("WeightPaint")
out.GetPointData().AddArray(colours)
""" % "\n".join("table[%d] = %r" % (JOINT_INDEX[name], c) for name, c in COLOURS)

reader = XMLMultiBlockDataReader(FileName=[os.path.join(here, "suzanne.vtm")])
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1200, 720]
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

# The bind pose at 70 % on the left, the animated frame on the right (x offsets in metres).
for t, offset, zoom, label in [(0.0, -1.9, 0.7, "bind pose, t = 0 s"), (time, 1.1, 1.0, "t = %.2f s" % time)]:
    rig = RigAnimation(Input=reader)  # noqa: F821 (defined by LoadPlugin)
    parts = []
    for port in (0, 1):
        frame = ForceTime(Input=OutputPort(rig, port))
        frame.IgnorePipelineTime = 1
        frame.ForcedTime = t
        placed = Transform(Input=frame)
        placed.Transform.Translate = [offset, 0, 0.35 * (1 - zoom)]
        placed.Transform.Scale = [zoom, zoom, zoom]
        parts.append(placed)
    paint = ProgrammableFilter(Input=parts[0])
    paint.OutputDataSetType = "vtkPolyData"
    paint.Script = PAINT
    display = Show(paint, view)
    display.ColorArrayName = ["POINTS", "WeightPaint"]
    display.MapScalars = 0
    display.Opacity = 0.6
    display.Specular = 0.2
    bones = Tube(Input=parts[1])
    bones.Radius = 0.025 * zoom
    bones.NumberofSides = 16
    bones_display = Show(bones, view)
    bones_display.AmbientColor = bones_display.DiffuseColor = [0.75, 0.08, 0.08]
    joints = Glyph(Input=parts[1], GlyphType="Sphere")
    joints.ScaleArray = ["POINTS", "No scale array"]
    joints.ScaleFactor = 0.09 * zoom
    joints.GlyphMode = "All Points"
    joints_display = Show(joints, view)
    joints_display.AmbientColor = joints_display.DiffuseColor = [0.15, 0.15, 0.15]
    caption = Text(Text=label)
    text = Show(caption, view)
    text.FontSize = 15
    text.Color = [0, 0, 0]
    text.WindowLocation = "Any Location"
    text.Position = [0.06 if offset < 0 else 0.52, 0.88]

heading = Show(Text(Text="weight paint:"), view)
heading.FontSize = 14
heading.Color = [0, 0, 0]
heading.WindowLocation = "Any Location"
heading.Position = [0.02, 0.19]
for i, (name, colour) in enumerate(COLOURS):
    key = Show(Text(Text=name), view)
    key.FontSize = 14
    key.Color = list(colour)
    key.WindowLocation = "Any Location"
    key.Position = [0.03, 0.15 - 0.04 * i]
note = Show(Text(Text="Suzanne rig: 7 joints (neck, head, crown, ears), bone-heat weights,\n"
                      "blendshapes Inflate / Twist / EarsUp, 2 s cycle of squad keys"), view)
note.FontSize = 13
note.Color = [0.3, 0.3, 0.3]
note.WindowLocation = "Lower Right Corner"

Render(view)  # the first render resets the camera: set it after
view.CameraFocalPoint = [-0.25, 0.0, 0.0]  # from the front (-y), a little above
view.CameraPosition = [-0.25, -9.0, 1.2]
view.CameraViewUp = [0, 0, 1]
view.CameraParallelProjection = 1
view.CameraParallelScale = 1.7
Render(view)
SaveScreenshot(out, view, ImageResolution=[1200, 720], CompressionLevel="9")
print("wrote", out)
