"""Builds the demo rig data/rigs/tail.vtm: a tapered tail (a closed tube, 2 m long) on a chain of
four bones, bone-heat skinning weights, one blendshape target ("Bulge", a muscle swelling round the
middle), and two seconds of keyframes (a travelling side-to-side wave of the joints, a twist of the
tip, the bulge pulsing), cyclic.

    PYTHONPATH=<build>/lib/python3/dist-packages /usr/bin/python3 data/rigs/make_tail_rig.py [out.vtm]

Everything is computed here: the mesh and the target from closed-form formulas, the weights by
vtkSkinningWeights (bone heat), the rig by vtkRigBuilder; the .vtm (with a folder tail/ of .vtp
files) is written by VTK's XML multiblock writer in binary (not appended) mode.
"""

import os
import sys

import numpy as np

import animkit
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter

LENGTH = 2.0  # metres
BONES = 4
RINGS = 96
SEGMENTS = 32


def radius(x):
    """Tail radius (m) at distance x from the root: 0.14 tapering to 0.04 at the tip."""
    return 0.14 - 0.10 * (x / LENGTH) ** 1.5


def tube(bulge=0.0):
    """Closed tapered tube along +x; `bulge` swells the radius by up to 35 % round x = 1 m."""
    x = np.linspace(0.0, LENGTH, RINGS + 1)
    r = radius(x) * (1.0 + bulge * 0.35 * np.exp(-(((x - 1.0) / 0.25) ** 2)))
    t = 2 * np.pi * np.arange(SEGMENTS) / SEGMENTS
    n_ring = (RINGS + 1) * SEGMENTS
    pts = np.zeros((n_ring + 2, 3))
    pts[:n_ring, 0] = np.repeat(x, SEGMENTS)
    pts[:n_ring, 1] = np.outer(r, np.cos(t)).ravel()
    pts[:n_ring, 2] = np.outer(r, np.sin(t)).ravel()
    pts[n_ring + 1, 0] = LENGTH
    tris = []
    for a in range(RINGS):
        for s in range(SEGMENTS):
            s1 = (s + 1) % SEGMENTS
            v00, v01 = a * SEGMENTS + s, a * SEGMENTS + s1
            v10, v11 = (a + 1) * SEGMENTS + s, (a + 1) * SEGMENTS + s1
            tris += [(v00, v11, v10), (v00, v01, v11)]
    for s in range(SEGMENTS):
        s1 = (s + 1) % SEGMENTS
        tris += [(n_ring, s1, s), (n_ring + 1, RINGS * SEGMENTS + s, RINGS * SEGMENTS + s1)]
    tris = np.asarray(tris, dtype=np.int64)
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(pts.astype(np.float32), deep=1))
    pd.SetPoints(p)
    cells = vtkCellArray()
    cells.SetData(
        numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(tris) + 1, 3, dtype=np.int64), deep=1),
        numpy_to_vtkIdTypeArray(tris.ravel(), deep=1),
    )
    pd.SetPolys(cells)
    return pd


def build(out_path):
    skeleton = animkit.vtkSkeletonSource()
    skeleton.SetNumberOfBones(BONES)
    skeleton.SetBoneLength(LENGTH / BONES)
    weights = animkit.vtkSkinningWeights()
    weights.SetMeshData(tube())
    weights.SetSkeletonConnection(skeleton.GetOutputPort())
    weights.SetMethodToBoneHeat()
    weights.SetMaximumInfluences(4)
    weights.GenerateJointWeightArraysOn()

    bulge = tube(bulge=1.0)
    name = vtkStringArray()
    name.SetName("Name")
    name.InsertNextValue("Bulge")
    bulge.GetFieldData().AddArray(name)

    rig = animkit.vtkRigBuilder()
    rig.SetMeshConnection(weights.GetOutputPort())
    rig.SetSkeletonConnection(skeleton.GetOutputPort())
    rig.AddBlendShapeData(bulge)
    # A wave travelling to the tip: joint j bends by +-A_j about z, a quarter period later than
    # joint j - 1; keys every 0.25 s over the 2 s cycle.
    times = np.arange(0.0, 2.0 + 1e-9, 0.25)
    for j, amplitude in zip(range(1, BONES), (20.0, 28.0, 36.0)):
        for t in times:
            angle = amplitude * np.sin(2 * np.pi * (t / 2.0) - 0.5 * np.pi * (j - 1))
            rig.AddJointRotationKeyAxisAngle("joint%d" % j, float(t), float(angle), 0.0, 0.0, 1.0)
    for t in times:
        rig.AddJointRotationKeyAxisAngle("joint0", float(t), 15.0 * np.sin(2 * np.pi * t / 2.0), 0.0, 1.0, 0.0)
        rig.AddJointRotationKeyAxisAngle("joint4", float(t), 60.0 * np.sin(2 * np.pi * t / 2.0), 1.0, 0.0, 0.0)
    for t, w in [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0), (1.5, 1.0), (2.0, 0.0)]:
        rig.AddBlendShapeWeightKey("Bulge", t, w)
    rig.SetRotationInterpolation(rig.ROTATION_SQUAD)
    rig.SetValueInterpolation(rig.VALUE_CATMULL_ROM)
    rig.CycleOn()

    write_rig(rig, out_path)
    return rig


def write_rig(rig, out_path):
    """Writes the rig multiblock of `rig` (a vtkRigBuilder) to `out_path` (.vtm and a folder of .vtp
    files beside it), binary and zlib-compressed (the demo rigs' format)."""
    writer = vtkXMLMultiBlockDataWriter()
    writer.SetInputConnection(rig.GetOutputPort())
    writer.SetFileName(out_path)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise SystemExit("could not write %s" % out_path)


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "tail.vtm")
    build(out)
    print("wrote", out)
