"""Builds the demo rig data/rigs/suzanne.vtm: Blender's Suzanne (data/suzanne/) on a branching
skeleton of seven joints (a neck/head chain from below the chin to the crown, and a two-joint branch
to each ear), bone-heat skinning weights, the three morph targets of data/suzanne as blendshapes
(Inflate, Twist, EarsUp), and two seconds of cyclic keyframes: the head turns once and nods twice,
the ears flap, EarsUp pulses twice and Inflate once.

    PYTHONPATH=<build>/lib/python3/dist-packages /usr/bin/python3 data/rigs/make_suzanne_rig.py [out.vtm]

The mesh and the targets are read from data/suzanne/*.vtp (targets named by their field data
"Name"); the skeleton polydata is written here in the layout of src/vtk/private/vtkAnimKitSkeletonIO.h
(vtkSkeletonSource makes straight chains only); the weights come from vtkSkinningWeights (bone heat),
the rig from vtkRigBuilder; the .vtm (with a folder suzanne/ of .vtp files) is written by VTK's XML
multiblock writer in binary (not appended) mode, zlib-compressed.
"""

import os
import sys

import numpy as np

import animkit
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from make_tail_rig import write_rig  # noqa: E402 (the demo rigs' writer, beside this script)
SUZANNE = os.path.join(os.path.dirname(HERE), "suzanne")
TARGETS = ("Inflate", "Twist", "EarsUp")

# The skeleton in the bind pose (metres; z up, the face looks towards -y, +x is Suzanne's left):
# name, parent, world position of the joint. Bind rotations are the identity, so each joint's bind
# frame is the world frame and its bind local translation is the offset from its parent.
JOINTS = (
    ("neck", -1, (0.0, 0.15, -0.95)),  # below the skull, behind the chin
    ("head", 0, (0.0, 0.15, -0.25)),  # just inside the bottom of the skull
    ("crown", 1, (0.0, 0.15, 0.75)),  # under the top of the head (a tip: owns no bone)
    ("ear_L", 1, (0.78, 0.24, 0.16)),  # where the left ear leaves the head
    ("ear_L_tip", 3, (1.26, 0.45, 0.26)),  # along the middle of the ear
    ("ear_R", 1, (-0.78, 0.24, 0.16)),
    ("ear_R_tip", 5, (-1.26, 0.45, 0.26)),
)

PERIOD = 2.0  # seconds
KEY_STEP = 0.25  # seconds between joint keys


def read_vtp(name):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(SUZANNE, "suzanne_%s.vtp" % name))
    reader.Update()
    out = vtkPolyData()
    out.DeepCopy(reader.GetOutput())
    return out


def skeleton_polydata():
    """The bind-pose skeleton polydata of JOINTS: points at the joints, a line per bone, and the
    arrays JointName, ParentIndex, (Bind)LocalRotation, (Bind)LocalTranslation, WorldTransform."""
    n = len(JOINTS)
    world = np.array([p for _, _, p in JOINTS], dtype=np.float64)
    parents = np.array([p for _, p, _ in JOINTS], dtype=np.int32)
    local = np.array([world[j] - (world[parents[j]] if parents[j] >= 0 else 0.0) for j in range(n)])
    rotation = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    transform = np.tile(np.eye(4), (n, 1, 1))
    transform[:, :3, 3] = world
    pd = vtkPolyData()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(world, deep=1))
    pd.SetPoints(points)
    lines = vtkCellArray()
    for j in range(n):
        if parents[j] >= 0:
            lines.InsertNextCell(2, [int(parents[j]), j])
    pd.SetLines(lines)
    names = vtkStringArray()
    names.SetName("JointName")
    for name, _, _ in JOINTS:
        names.InsertNextValue(name)
    pd.GetPointData().AddArray(names)
    parent_array = vtkIntArray()
    parent_array.SetName("ParentIndex")
    for p in parents:
        parent_array.InsertNextValue(int(p))
    pd.GetPointData().AddArray(parent_array)
    for name, values in (
        ("LocalRotation", rotation),
        ("LocalTranslation", local),
        ("BindLocalRotation", rotation),
        ("BindLocalTranslation", local),
        ("WorldTransform", transform.reshape(n, 16)),
    ):
        a = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        a.SetName(name)
        pd.GetPointData().AddArray(a)
    return pd


def joint_keys():
    """The joint rotation keys: (joint, time (s), angle (degrees), axis in the joint's bind frame,
    which is the world frame), every KEY_STEP over [0, PERIOD]. All angles vanish at t = 0, 1 s and
    2 s: the bind pose."""
    keys = []
    for t in np.arange(0.0, PERIOD + 1e-9, KEY_STEP):
        s = 2 * np.pi * t / PERIOD
        keys.append(("neck", t, 25.0 * np.sin(s), (0.0, 0.0, 1.0)))  # turns to Suzanne's left, then right
        keys.append(("head", t, 12.0 * np.sin(2 * s), (1.0, 0.0, 0.0)))  # nods twice
        keys.append(("ear_L", t, 20.0 * np.sin(2 * s), (0.0, 1.0, 0.0)))  # ears flap down and up
        keys.append(("ear_R", t, -20.0 * np.sin(2 * s), (0.0, 1.0, 0.0)))
    return keys


# Blendshape weight keys: (target, time (s), weight). EarsUp pulses twice (0, 1, 0, 1, 0 every
# 0.5 s: Catmull-Rom tangents vanish at every key, no overshoot); Inflate swells once,
# 0.6 sin^2(pi t / 2) sampled every KEY_STEP (its Catmull-Rom curve stays within [0, 0.6]); Twist stays
# at 0 (unkeyed).
WEIGHT_KEYS = [("EarsUp", t, w) for t, w in [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0), (1.5, 1.0), (2.0, 0.0)]] + [
    ("Inflate", float(t), float(0.6 * np.sin(np.pi * t / PERIOD) ** 2)) for t in np.arange(0.0, PERIOD + 1e-9, KEY_STEP)
]


def build(out_path):
    base = read_vtp("base")
    base.GetFieldData().RemoveArray("Name")  # "Basis": the rig's mesh is not a target
    weights = animkit.vtkSkinningWeights()
    weights.SetMeshData(base)
    weights.SetSkeletonData(skeleton_polydata())
    weights.SetMethodToBoneHeat()
    weights.SetMaximumInfluences(4)

    rig = animkit.vtkRigBuilder()
    rig.SetMeshConnection(weights.GetOutputPort())
    rig.SetSkeletonData(skeleton_polydata())
    for name in TARGETS:
        target = read_vtp(name)
        if target.GetFieldData().GetAbstractArray("Name").GetValue(0) != name:
            raise SystemExit("data/suzanne/suzanne_%s.vtp: field data Name is not '%s'" % (name, name))
        rig.AddBlendShapeData(target)
    for joint, t, angle, axis in joint_keys():
        rig.AddJointRotationKeyAxisAngle(joint, float(t), float(angle), *axis)
    for target, t, w in WEIGHT_KEYS:
        rig.AddBlendShapeWeightKey(target, t, w)
    rig.SetRotationInterpolation(rig.ROTATION_SQUAD)
    rig.SetValueInterpolation(rig.VALUE_CATMULL_ROM)
    rig.CycleOn()

    write_rig(rig, out_path)
    return rig, weights


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "suzanne.vtm")
    _, w = build(out)
    print("wrote", out, "(bone heat: %d vertices saw no bone, %d weights clamped)"
          % (w.GetNumberOfInvisibleVertices(), w.GetNumberOfClampedWeights()))
