"""The Suzanne demo rig (data/rigs/suzanne.vtm, made by data/rigs/make_suzanne_rig.py): its layout
and inputs (the bind mesh and targets are data/suzanne's), sane bone-heat weights (a partition of
unity, in [0, 1], every vertex held by a bone), vtkRigAnimation at several times against an
independent numpy evaluation (Catmull-Rom weights and squad rotations of the keys, forward
kinematics, F = F0 + sum_i w_i (F_i - F0), then LBS by the posed skeleton), the bind mesh at the
bind time, and that re-running the script reproduces the committed file."""

import importlib.util
import os

import numpy as np
import pytest

import animkit
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataReader, vtkXMLPolyDataReader
from test_skinning_rig import quat_mul, slerp
from vtk_errors import ErrorObserver

DATA = os.environ.get("ANIMKIT_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))
RIG = os.path.join(DATA, "rigs", "suzanne.vtm")
JOINTS = ["neck", "head", "crown", "ear_L", "ear_L_tip", "ear_R", "ear_R_tip"]
TARGETS = ["Inflate", "Twist", "EarsUp"]
TOLERANCE = 1e-5  # metres: the points are float32, the head 2.65 m wide


def read_rig(path=RIG):
    reader = vtkXMLMultiBlockDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader


def points(pd):
    return vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)


def point_array(pd, name):
    return vtk_to_numpy(pd.GetPointData().GetArray(name)).astype(np.float64)


def field_array(pd, name):
    return vtk_to_numpy(pd.GetFieldData().GetArray(name)).astype(np.float64)


def suzanne(name):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(DATA, "suzanne", "suzanne_%s.vtp" % name))
    reader.Update()
    return reader.GetOutput()


# --- numpy reference of the keyframe interpolation (the formulas of src/core/keyframe) -----------


def qconj(q):
    return np.array([q[0], -q[1], -q[2], -q[3]])


def qlog(q):
    n = np.linalg.norm(q[1:])
    return np.zeros(3) if n < 1e-300 else np.arctan2(n, q[0]) / n * q[1:]


def qexp(v):
    a = np.linalg.norm(v)
    return np.concatenate([[np.cos(a)], (np.sin(a) / a if a > 1e-12 else 1.0) * v])


def squad_cyclic(times, quats, t):
    """Shoemake's squad through cyclic keys: a_k = q_k exp(-(log(q_k^-1 q_k+1) + log(q_k^-1 q_k-1)) / 4),
    the end keys' neighbours taken across the seam; squad = slerp(slerp(q_k, q_k+1, u),
    slerp(a_k, a_k+1, u), 2u(1 - u))."""
    n = len(times)
    t = times[0] + (t - times[0]) % (times[-1] - times[0]) if t > times[-1] else t

    def control(k):
        prev = quats[k - 1] if k > 0 else quats[n - 2]
        nxt = quats[k + 1] if k < n - 1 else quats[1]
        qi = qconj(quats[k])
        a = quat_mul(quats[k], qexp(-0.25 * (qlog(quat_mul(qi, nxt)) + qlog(quat_mul(qi, prev)))))
        return a / np.linalg.norm(a)

    k = min(np.searchsorted(times, t, side="right") - 1, n - 2)
    u = (t - times[k]) / (times[k + 1] - times[k])
    return slerp(slerp(quats[k], quats[k + 1], u), slerp(control(k), control(k + 1), u), 2 * u * (1 - u))


def catmull_rom_cyclic(times, values, t):
    """Cubic Hermite through cyclic keys with m_k = (p_k+1 - p_k-1) / (t_k+1 - t_k-1), the end
    keys' neighbours taken across the seam."""
    n, period = len(times), times[-1] - times[0]
    t = times[0] + (t - times[0]) % period if t > times[-1] else t

    def tangent(k):
        if 0 < k < n - 1:
            return (values[k + 1] - values[k - 1]) / (times[k + 1] - times[k - 1])
        return (values[1] - values[n - 2]) / (times[1] + period - (times[n - 2] - period))

    k = min(np.searchsorted(times, t, side="right") - 1, n - 2)
    h = times[k + 1] - times[k]
    u = (t - times[k]) / h
    h00, h10, h01, h11 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2
    return h00 * values[k] + h10 * h * tangent(k) + h01 * values[k + 1] + h11 * h * tangent(k + 1)


def rotation_matrix(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def forward_kinematics(skeleton, rotations):
    """World 4x4 transforms of the joints: local = (BindLocalTranslation, BindLocalRotation q_j)."""
    parents = point_array(skeleton, "ParentIndex").astype(int)
    bind_q = point_array(skeleton, "BindLocalRotation")
    bind_t = point_array(skeleton, "BindLocalTranslation")
    out = np.zeros((len(parents), 4, 4))
    for j, parent in enumerate(parents):
        local = np.eye(4)
        local[:3, :3] = rotation_matrix(quat_mul(bind_q[j], rotations[j]))
        local[:3, 3] = bind_t[j]
        out[j] = local if parent < 0 else out[parent] @ local
    return out


def reference(rig, t):
    """numpy evaluation of the rig at time t: (weights per target, posed world transforms, mesh)."""
    mesh, skeleton, shapes = (rig.GetBlock(b) for b in range(3))
    weight_keys = field_array(skeleton, "BlendShapeWeightKeys")
    weights = np.zeros(shapes.GetNumberOfBlocks())
    for i in range(len(weights)):
        keys = weight_keys[weight_keys[:, 0] == i]
        if len(keys):
            keys = keys[np.argsort(keys[:, 1])]
            weights[i] = catmull_rom_cyclic(keys[:, 1], keys[:, 2], t)
    rotation_keys = field_array(skeleton, "JointRotationKeys")
    rotations = []
    for j in range(skeleton.GetNumberOfPoints()):
        keys = rotation_keys[rotation_keys[:, 0] == j]
        keys = keys[np.argsort(keys[:, 1])]
        rotations.append(squad_cyclic(keys[:, 1], keys[:, 2:], t) if len(keys) else np.array([1.0, 0, 0, 0]))
    posed = forward_kinematics(skeleton, rotations)
    f0 = points(mesh)
    blended = f0 + sum(w * (points(shapes.GetBlock(i)) - f0) for i, w in enumerate(weights))
    bones = posed @ np.linalg.inv(forward_kinematics(skeleton, [np.array([1.0, 0, 0, 0])] * len(rotations)))
    idx = point_array(mesh, "SkinJointIndices").astype(int)
    w = point_array(mesh, "SkinWeights")
    homogeneous = np.hstack([blended, np.ones((len(blended), 1))])
    skinned = np.zeros_like(blended)
    for s in range(idx.shape[1]):
        skinned += w[:, s : s + 1] * np.einsum("vij,vj->vi", bones[idx[:, s], :3, :], homogeneous)
    return weights, posed, skinned, blended


# --- tests ---------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rig():
    return read_rig().GetOutput()


def test_layout_and_inputs(rig):
    assert [rig.GetMetaData(b).Get(rig.NAME()) for b in range(3)] == ["Mesh", "Skeleton", "BlendShapes"]
    mesh, skeleton, shapes = (rig.GetBlock(b) for b in range(3))
    base = suzanne("base")
    assert mesh.GetNumberOfPoints() == 2012 and mesh.GetNumberOfCells() == 1968
    np.testing.assert_array_equal(points(mesh), points(base))
    np.testing.assert_array_equal(vtk_to_numpy(mesh.GetPolys().GetData()), vtk_to_numpy(base.GetPolys().GetData()))
    assert [shapes.GetMetaData(i).Get(shapes.NAME()) for i in range(shapes.GetNumberOfBlocks())] == TARGETS
    for i, name in enumerate(TARGETS):
        np.testing.assert_array_equal(points(shapes.GetBlock(i)), points(suzanne(name)))
    names = skeleton.GetPointData().GetAbstractArray("JointName")
    assert [names.GetValue(j) for j in range(names.GetNumberOfValues())] == JOINTS
    np.testing.assert_array_equal(point_array(skeleton, "ParentIndex"), [-1, 0, 1, 1, 3, 1, 5])
    assert int(field_array(skeleton, "Cycle")[0]) == 1
    assert int(field_array(skeleton, "RotationInterpolation")[0]) == 2  # squad
    assert int(field_array(skeleton, "ValueInterpolation")[0]) == 2  # Catmull-Rom
    # The stored bind world transforms are the forward kinematics of the bind arrays.
    bind = forward_kinematics(skeleton, [np.array([1.0, 0, 0, 0])] * len(JOINTS))
    np.testing.assert_allclose(point_array(skeleton, "WorldTransform").reshape(-1, 4, 4), bind, atol=1e-15)
    np.testing.assert_allclose(points(skeleton), bind[:, :3, 3], atol=1e-15)


def test_weights_are_sane(rig):
    mesh, skeleton = rig.GetBlock(0), rig.GetBlock(1)
    w = point_array(mesh, "SkinWeights")
    idx = point_array(mesh, "SkinJointIndices").astype(int)
    assert w.shape == (2012, 4) and idx.shape == (2012, 4)
    assert np.isfinite(w).all()
    assert w.min() >= 0.0 and w.max() <= 1.0
    np.testing.assert_allclose(w.sum(axis=1), 1.0, atol=1e-12)
    assert w.max(axis=1).min() >= 0.25  # every vertex is held by some bone
    assert idx.min() >= 0 and idx.max() < len(JOINTS)
    dense = np.zeros((len(w), len(JOINTS)))
    np.add.at(dense, (np.repeat(np.arange(len(w)), 4), idx.ravel()), w.ravel())
    # Joints that own no bone (the crown and the ear tips) get no weight; the head holds the skull
    # (near the ears a little less), each ear joint its ear's tip, the neck a share of the chin.
    for tip in ("crown", "ear_L_tip", "ear_R_tip"):
        assert dense[:, JOINTS.index(tip)].max() == 0.0
    p = points(mesh)
    top = dense[p[:, 2] > 0.8, JOINTS.index("head")]
    assert top.min() > 0.8 and top.mean() > 0.9
    assert dense[p[:, 0] > 1.2, JOINTS.index("ear_L")].min() > 0.7
    assert dense[p[:, 0] < -1.2, JOINTS.index("ear_R")].min() > 0.7
    assert dense[p[:, 2] < -0.9, JOINTS.index("neck")].min() > 0.2
    # Left and right mirror each other (x -> -x; the mesh itself is symmetric to 1.5e-6 m).
    mirror = np.array([np.argmin(np.linalg.norm(p - q * [-1, 1, 1], axis=1)) for q in p])
    swap = [0, 1, 2, 5, 6, 3, 4]
    np.testing.assert_allclose(dense[mirror][:, swap], dense, atol=1e-5)


@pytest.mark.parametrize("t", [0.0, 0.25, 0.4, 0.5, 0.85, 1.0, 1.3, 2.0, 2.6])
def test_animation_matches_numpy(rig, t):
    anim = animkit.vtkRigAnimation()
    anim.SetInputData(rig)
    errors = ErrorObserver(anim)
    anim.UpdateTimeStep(t)
    assert not errors.messages, errors.text()
    weights, posed, skinned, blended = reference(rig, t)
    got = [anim.GetEvaluatedWeight(i) for i in range(anim.GetNumberOfEvaluatedWeights())]
    np.testing.assert_allclose(got, weights, atol=1e-12, err_msg="weights at t=%g" % t)
    world = point_array(anim.GetOutput(1), "WorldTransform").reshape(-1, 4, 4)
    np.testing.assert_allclose(world, posed, atol=1e-10, err_msg="pose at t=%g" % t)
    np.testing.assert_allclose(points(anim.GetOutput(0)), skinned, atol=TOLERANCE, err_msg="mesh at t=%g" % t)
    if t in (0.5, 1.0):  # keys: the weights are the keyed ones
        np.testing.assert_allclose(weights, {0.5: [0.3, 0, 1], 1.0: [0.6, 0, 0]}[t], atol=1e-12)
    assert weights.min() >= 0.0 and weights.max() <= 1.0  # the Catmull-Rom curves do not overshoot
    if t in (0.0, 1.0, 2.0):  # every joint angle is zero: the blended mesh, unskinned
        np.testing.assert_allclose(points(anim.GetOutput(0)), blended, atol=TOLERANCE)
    if t in (0.0, 2.0):  # and no blendshape either: the bind mesh
        np.testing.assert_allclose(points(anim.GetOutput(0)), points(rig.GetBlock(0)), atol=TOLERANCE)
    if t == 0.4:  # a frame that moves: the check above is not vacuous
        assert np.abs(points(anim.GetOutput(0)) - points(rig.GetBlock(0))).max() > 0.3


def test_weight_curves_stay_in_range(rig):
    """The keyed weights' Catmull-Rom curves stay in [0, 1] over the whole cycle (no overshoot into
    a negative Inflate or an EarsUp past its target)."""
    keys = field_array(rig.GetBlock(1), "BlendShapeWeightKeys")
    for i in np.unique(keys[:, 0]):
        k = keys[keys[:, 0] == i]
        k = k[np.argsort(k[:, 1])]
        curve = [catmull_rom_cyclic(k[:, 1], k[:, 2], t) for t in np.linspace(0.0, 2.0, 401)]
        assert min(curve) >= -1e-15 and max(curve) <= 1.0 + 1e-15, TARGETS[int(i)]


def test_cycle_repeats(rig):
    anim = animkit.vtkRigAnimation()
    anim.SetInputData(rig)
    frames = []
    for t in (0.7, 2.7):
        anim.UpdateTimeStep(t)
        out = vtkPolyData()
        out.DeepCopy(anim.GetOutput(0))
        frames.append(points(out))
    np.testing.assert_allclose(frames[1], frames[0], atol=TOLERANCE)


def test_script_reproduces_the_committed_rig(rig, tmp_path):
    spec = importlib.util.spec_from_file_location("make_suzanne_rig", os.path.join(DATA, "rigs", "make_suzanne_rig.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    path = str(tmp_path / "suzanne.vtm")
    module.build(path)
    again = read_rig(path).GetOutput()

    def compare(a, b, where):
        assert a.GetNumberOfPoints() == b.GetNumberOfPoints(), where
        np.testing.assert_array_equal(points(a), points(b), err_msg=where)
        for cells in ("GetPolys", "GetLines"):
            np.testing.assert_array_equal(
                vtk_to_numpy(getattr(a, cells)().GetData()), vtk_to_numpy(getattr(b, cells)().GetData()), err_msg=where
            )
        for data in ("GetPointData", "GetFieldData"):
            da, db = getattr(a, data)(), getattr(b, data)()
            assert da.GetNumberOfArrays() == db.GetNumberOfArrays(), where
            for i in range(da.GetNumberOfArrays()):
                x, y = da.GetAbstractArray(i), db.GetAbstractArray(da.GetArrayName(i))
                assert y is not None, (where, da.GetArrayName(i))
                if x.IsNumeric():
                    np.testing.assert_allclose(
                        vtk_to_numpy(y), vtk_to_numpy(x), rtol=0, atol=1e-12, err_msg="%s %s" % (where, x.GetName())
                    )
                else:
                    assert [y.GetValue(k) for k in range(y.GetNumberOfValues())] == [
                        x.GetValue(k) for k in range(x.GetNumberOfValues())
                    ], (where, x.GetName())

    compare(rig.GetBlock(0), again.GetBlock(0), "Mesh")
    compare(rig.GetBlock(1), again.GetBlock(1), "Skeleton")
    shapes, shapes_again = rig.GetBlock(2), again.GetBlock(2)
    assert shapes.GetNumberOfBlocks() == shapes_again.GetNumberOfBlocks()
    for i in range(shapes.GetNumberOfBlocks()):
        compare(shapes.GetBlock(i), shapes_again.GetBlock(i), TARGETS[i])
