"""vtkMassSpringCloth and vtkMassSpringClothComparison from plain Python: output layout, the energy
table, the frame cache (steps counted), abort and resume, the two-mass exercise against the closed
form of the damped two-body spring, obstacles, and an error message for each bad input."""

import math

import numpy as np
import pytest

import animkit
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkCompositeDataSet, vtkPolyData
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkFiltersSources import vtkLineSource, vtkPlaneSource, vtkSphereSource
from vtk_errors import ErrorObserver

ENERGY_COLUMNS = ["Time", "Kinetic", "StructuralPotential", "ShearPotential", "BendPotential",
                  "GravityPotential", "WindWork", "ContactWork", "PinWork", "Dissipated", "Total", "RelativeDrift",
                  "MaxStrain", "Iterations", "Residual"]


def points(pd):
    return vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)


def point_array(pd, name):
    return vtk_to_numpy(pd.GetPointData().GetArray(name)).astype(np.float64)


def cell_array(pd, name):
    return vtk_to_numpy(pd.GetCellData().GetArray(name)).astype(np.float64)


def field_string(data, name):
    return data.GetFieldData().GetAbstractArray(name).GetValue(0)


def table_columns(table):
    return {table.GetColumnName(c): vtk_to_numpy(table.GetColumn(c)).astype(np.float64)
            for c in range(table.GetNumberOfColumns())}


def small_cloth(**properties):
    f = animkit.vtkMassSpringCloth()
    f.SetResolution(5, 4)
    f.SetSize(0.4, 0.3)
    f.SetTimeStep(1e-3)
    f.SetSubsteps(10)
    f.SetNumberOfFrames(20)
    for name, value in properties.items():
        getattr(f, "Set" + name)(*value if isinstance(value, tuple) else (value,))
    return f


def update_frame(f, k):
    """Requests frame k (time k * Substeps * TimeStep) and returns (cloth, table)."""
    f.UpdateInformation()
    f.UpdateTimeStep(k * f.GetSubsteps() * f.GetTimeStep())
    return f.GetOutputDataObject(0), f.GetOutputDataObject(1)


def polydata(xyz, lines=(), polys=(), **arrays):
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    for p in xyz:
        pts.InsertNextPoint(*p)
    pd.SetPoints(pts)
    for kind, cells in (("lines", lines), ("polys", polys)):
        if cells:
            ca = vtkCellArray()
            for c in cells:
                ca.InsertNextCell(len(c), c)
            pd.SetLines(ca) if kind == "lines" else pd.SetPolys(ca)
    for name, values in arrays.items():
        a = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=1)
        a.SetName(name)
        pd.GetPointData().AddArray(a)
    return pd


def test_source_outputs_cloth_arrays_and_energy_table():
    f = small_cloth()
    cloth, table = update_frame(f, 3)
    assert cloth.GetNumberOfPoints() == 20
    assert cloth.GetNumberOfPolys() == 2 * 4 * 3
    for name in ("Velocity", "Force", "Pinned"):
        assert cloth.GetPointData().GetArray(name) is not None, name
    assert cloth.GetPointData().GetArray("Velocity").GetNumberOfComponents() == 3
    assert cloth.GetCellData().GetArray("Strain").GetNumberOfTuples() == 24
    assert cloth.GetCellData().GetArray("EnergyDensity").GetNumberOfTuples() == 24
    assert field_string(cloth, "Status") == "ok"
    assert [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())] == ENERGY_COLUMNS
    assert table.GetNumberOfRows() == 4
    cols = table_columns(table)
    np.testing.assert_allclose(cols["Time"], [0.0, 0.01, 0.02, 0.03], rtol=0, atol=1e-15)
    parts = (cols["Kinetic"] + cols["StructuralPotential"] + cols["ShearPotential"] + cols["BendPotential"]
             + cols["GravityPotential"] + cols["Dissipated"] - cols["WindWork"] - cols["ContactWork"] - cols["PinWork"])
    np.testing.assert_allclose(cols["Total"], parts, rtol=0, atol=1e-12)
    # No obstacles, fixed pins: neither does work.
    assert np.all(cols["ContactWork"] == 0.0) and np.all(cols["PinWork"] == 0.0)
    # The two top corners are pinned (vertex (i, j) has index i * nx + j, top row i = ny - 1).
    pinned = point_array(cloth, "Pinned")
    assert list(np.nonzero(pinned)[0]) == [15, 19]
    # Time steps: frame k at k * Substeps * TimeStep.
    info = f.GetOutputInformation(0)
    steps = info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert len(steps) == 21
    np.testing.assert_allclose(steps, np.arange(21) * 0.01, rtol=0, atol=1e-15)
    assert tuple(info.Get(vtkStreamingDemandDrivenPipeline.TIME_RANGE())) == pytest.approx((0.0, 0.2))


def test_frame_cache_costs_one_frame_of_steps_per_later_request():
    f = small_cloth()
    update_frame(f, 5)
    assert f.GetNumberOfStepsTaken() == 50
    update_frame(f, 6)
    assert f.GetNumberOfStepsTaken() == 60
    update_frame(f, 7)
    assert f.GetNumberOfStepsTaken() == 70
    cloth7 = points(f.GetOutputDataObject(0)).copy()
    _, table = update_frame(f, 2)  # going back: served from the cache
    assert f.GetNumberOfStepsTaken() == 70
    assert table.GetNumberOfRows() == 3
    cloth, _ = update_frame(f, 7)
    assert f.GetNumberOfStepsTaken() == 70
    np.testing.assert_array_equal(points(cloth), cloth7)
    # A property change discards the cache; setting the same value again does not.
    f.SetStructuralStiffness(f.GetStructuralStiffness())
    update_frame(f, 7)
    assert f.GetNumberOfStepsTaken() == 70
    # NumberOfFrames only limits the run: the cached frames stay.
    f.SetNumberOfFrames(30)
    update_frame(f, 8)
    assert f.GetNumberOfStepsTaken() == 80
    f.SetStructuralStiffness(900.0)
    update_frame(f, 1)
    assert f.GetNumberOfStepsTaken() == 10
    assert f.GetNumberOfCachedFrames() == 2


def test_output_arrays_are_reused_only_when_nobody_else_holds_them():
    f = small_cloth()
    cloth, _ = update_frame(f, 2)
    held = cloth.GetPointData().GetArray("Velocity")  # a consumer keeps frame 2's velocities
    held_points = cloth.GetPoints()
    velocity2, points2 = vtk_to_numpy(held).copy(), points(cloth).copy()
    strain2 = cell_array(cloth, "Strain").copy()
    bounds2 = cloth.GetBounds()
    cloth, _ = update_frame(f, 6)
    # What was handed out is untouched; the new frame is in other arrays.
    np.testing.assert_array_equal(vtk_to_numpy(held), velocity2)
    np.testing.assert_array_equal(vtk_to_numpy(held_points.GetData()), points2)
    assert cloth.GetPointData().GetArray("Velocity") is not held
    assert not np.array_equal(point_array(cloth, "Velocity"), velocity2)
    del held, held_points
    # Unheld arrays are overwritten in place; the values, ranges and bounds follow the frame.
    expected, buffers = {}, set()
    for k in (3, 7, 4):
        cloth, _ = update_frame(f, k)
        buffers.add((cloth.GetPoints().GetData().GetVoidPointer(0),
                     cloth.GetPointData().GetArray("Velocity").GetVoidPointer(0),
                     cloth.GetCellData().GetArray("Strain").GetVoidPointer(0)))
        expected[k] = (points(cloth).copy(), point_array(cloth, "Velocity").copy(),
                       point_array(cloth, "Force").copy(), cell_array(cloth, "Strain").copy(),
                       cell_array(cloth, "EnergyDensity").copy())
    for k in (7, 3, 4, 2):
        cloth, _ = update_frame(f, k)
        got = (points(cloth), point_array(cloth, "Velocity"), point_array(cloth, "Force"),
               cell_array(cloth, "Strain"), cell_array(cloth, "EnergyDensity"))
        if k == 2:
            np.testing.assert_array_equal(got[0], points2)
            np.testing.assert_array_equal(got[1], velocity2)
            np.testing.assert_array_equal(got[3], strain2)
            assert cloth.GetBounds() == bounds2
            continue
        for a, b in zip(got, expected[k]):
            np.testing.assert_array_equal(a, b)
        z = points(cloth)[:, 2]
        assert cloth.GetBounds()[4] == z.min() and cloth.GetBounds()[5] == z.max()
        vz = point_array(cloth, "Velocity")[:, 2]
        assert cloth.GetPointData().GetArray("Velocity").GetRange(2) == (vz.min(), vz.max())
    assert len(buffers) == 1  # the same memory for frames 3, 7 and 4
    assert cloth.GetNumberOfPolys() == 24
    assert f.GetNumberOfStepsTaken() == 70


def test_force_and_cell_diagnostics_can_be_left_out_without_discarding_the_cache():
    f = small_cloth()
    cloth, _ = update_frame(f, 4)
    force4 = point_array(cloth, "Force").copy()
    strain4 = cell_array(cloth, "Strain").copy()
    assert f.GetComputeForce() == 1 and f.GetComputeCellDiagnostics() == 1
    f.ComputeForceOff()
    cloth, _ = update_frame(f, 4)
    assert cloth.GetPointData().GetArray("Force") is None
    assert cloth.GetCellData().GetArray("Strain") is not None
    assert cloth.GetPointData().GetArray("Velocity") is not None
    f.ComputeCellDiagnosticsOff()
    cloth, _ = update_frame(f, 5)
    assert cloth.GetPointData().GetArray("Force") is None
    assert cloth.GetCellData().GetArray("Strain") is None
    assert cloth.GetCellData().GetArray("EnergyDensity") is None
    assert cloth.GetNumberOfPolys() == 24
    assert f.GetNumberOfStepsTaken() == 50  # one more frame, nothing replayed
    f.ComputeForceOn()
    f.ComputeCellDiagnosticsOn()
    cloth, _ = update_frame(f, 4)
    np.testing.assert_array_equal(point_array(cloth, "Force"), force4)
    np.testing.assert_array_equal(cell_array(cloth, "Strain"), strain4)
    assert f.GetNumberOfStepsTaken() == 50


def test_last_request_times_split_steps_cache_and_output():
    f = small_cloth()
    update_frame(f, 3)
    times = f.GetLastRequestTimes()
    assert len(times) == 6 and all(t >= 0.0 for t in times)
    assert times[0] > 0.0 and times[2] > 0.0
    update_frame(f, 1)  # from the cache: no steps, no copies
    times = f.GetLastRequestTimes()
    assert times[1] == 0.0 and times[4] == 0.0 and times[2] > 0.0


def test_a_time_dependent_input_is_read_once_and_does_not_restart_the_run():
    from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase

    class AnimatedLine(VTKPythonAlgorithmBase):
        """Two points whose separation grows with the requested time (times 0, 1, 2)."""

        def __init__(self):
            VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1, outputType="vtkPolyData")
            self.requests = []

        def RequestInformation(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            info.Set(vtkStreamingDemandDrivenPipeline.TIME_STEPS(), [0.0, 1.0, 2.0], 3)
            info.Set(vtkStreamingDemandDrivenPipeline.TIME_RANGE(), [0.0, 2.0], 2)
            return 1

        def RequestData(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            t = info.Get(vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP()) \
                if info.Has(vtkStreamingDemandDrivenPipeline.UPDATE_TIME_STEP()) else None
            self.requests.append(t)
            out = vtkPolyData.GetData(outInfo)
            out.ShallowCopy(polydata([(0, 0, 0), (1.0 + (t or 0.0), 0, 0)], lines=[(0, 1)]))
            return 1

    line = AnimatedLine()
    f = animkit.vtkMassSpringCloth()
    f.SetInputConnection(0, line.GetOutputPort())
    f.SetTimeStep(1e-3)
    f.SetSubsteps(10)
    f.SetNumberOfFrames(20)
    f.SetGravity(0.0, 0.0, 0.0)
    for k in (1, 2, 3):
        cloth, _ = update_frame(f, k)
    assert f.GetNumberOfStepsTaken() == 30
    assert line.requests == [None]
    assert points(cloth)[1, 0] == pytest.approx(1.0)  # the input at its first time, at rest
    # The filter advertises its own frames, not the input's times.
    steps = f.GetOutputInformation(0).Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert len(steps) == 21


def test_time_between_frames_shows_the_previous_frame():
    f = small_cloth()
    f.UpdateInformation()
    f.UpdateTimeStep(0.0349)
    cloth = f.GetOutputDataObject(0)
    assert cloth.GetFieldData().GetArray("Frame").GetValue(0) == 3
    assert f.GetOutputDataObject(1).GetNumberOfRows() == 4
    f.UpdateTimeStep(99.0)  # beyond the last frame: the last frame
    assert f.GetOutputDataObject(0).GetFieldData().GetArray("Frame").GetValue(0) == 20


def test_abort_drops_the_partial_frame_and_a_later_request_resumes_exactly():
    reference = small_cloth()
    expected, _ = update_frame(reference, 8)
    expected = points(expected).copy()

    f = small_cloth()
    update_frame(f, 2)
    calls = []

    def abort_once(obj, event):
        calls.append(obj.GetProgress())
        if len(calls) == 3:
            obj.SetAbortExecute(1)

    tag = f.AddObserver(vtkCommand.ProgressEvent, abort_once)
    cloth, _ = update_frame(f, 8)
    # Progress: the executive's 0, then one event per step (1/60, 2/60: abort during the second
    # step of frame 3, which is dropped).
    assert calls[:3] == pytest.approx([0.0, 1 / 60, 2 / 60])
    assert cloth.GetNumberOfPoints() == 0  # aborted: empty output
    assert f.GetNumberOfCachedFrames() == 3
    assert f.GetNumberOfStepsTaken() == 22
    f.RemoveObserver(tag)
    f.SetAbortExecute(0)
    cloth, table = update_frame(f, 8)
    # Resumed: replay of frames 1-2 (20 steps), then frames 3-8 (60 steps), same numbers.
    assert f.GetNumberOfStepsTaken() == 22 + 20 + 60
    assert table.GetNumberOfRows() == 9
    np.testing.assert_array_equal(points(cloth), expected)


def two_mass(m1, m2, l, scale, v1, v2):
    return polydata([(0.0, 0.0, 0.0), (l, 0.0, 0.0)], lines=[(0, 1)], Mass=[m1, m2],
                    Velocity=[v1, v2])


def two_body_closed_form(t, m1, m2, ks, kd, l, l0, v1, v2):
    """Positions x1(t), x2(t) (along x) of two masses joined by a damped spring moving on a line:
    the centre of mass moves uniformly; the separation r obeys mu r'' = -ks (r - l0) - kd r'
    (underdamped), r(0) = l, r'(0) = v2 - v1."""
    mu = m1 * m2 / (m1 + m2)
    w0 = math.sqrt(ks / mu)
    zeta = kd / (2.0 * math.sqrt(ks * mu))
    wd = w0 * math.sqrt(1.0 - zeta * zeta)
    a = l - l0
    rdot = v2 - v1
    b = (rdot + zeta * w0 * a) / wd
    r = l0 + np.exp(-zeta * w0 * t) * (a * np.cos(wd * t) + b * np.sin(wd * t))
    c = (m2 * l) / (m1 + m2) + (m1 * v1 + m2 * v2) / (m1 + m2) * t
    return c - m2 / (m1 + m2) * r, c + m1 / (m1 + m2) * r


def test_two_mass_exercise_matches_the_damped_two_body_closed_form():
    m1, m2, ks, kd, l, scale = 0.3, 0.7, 40.0, 0.15, 1.0, 0.8
    v1 = (0.2, 0.0, 0.0)
    v2 = (-0.1, 0.0, 0.0)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, two_mass(m1, m2, l, scale, v1, v2))
    f.SetIntegratorToRK4()
    f.SetTimeStep(2e-4)
    f.SetSubsteps(250)
    f.SetNumberOfFrames(20)
    f.SetStructuralStiffness(ks)
    f.SetStructuralDamping(kd)
    f.SetRestLengthScale(scale)
    f.SetGravity(0.0, 0.0, 0.0)
    f.SetMass(123.0)  # ignored: the Mass array gives the masses
    for k in (1, 4, 9, 20):
        cloth, table = update_frame(f, k)
        t = k * 0.05
        x1, x2 = two_body_closed_form(t, m1, m2, ks, kd, l, scale * l, v1[0], v2[0])
        x = points(cloth)
        np.testing.assert_allclose(x[:, 0], [x1, x2], rtol=0, atol=1e-9)
        np.testing.assert_allclose(x[:, 1:], 0.0, atol=1e-15)
    # One line cell per spring: its strain and energy per unit rest length.
    assert cloth.GetNumberOfLines() == 1
    l0 = scale * l
    length = x[1, 0] - x[0, 0]
    assert cell_array(cloth, "Strain")[0] == pytest.approx((length - l0) / l0, abs=1e-12)
    assert cell_array(cloth, "EnergyDensity")[0] == pytest.approx(0.5 * ks * (length - l0) ** 2 / l0, abs=1e-12)
    # The ledger: kinetic energy from the closed form's velocities, damping losses in Dissipated.
    cols = table_columns(table)
    assert cols["StructuralPotential"][-1] == pytest.approx(0.5 * ks * (length - l0) ** 2, rel=1e-9)
    assert cols["Dissipated"][-1] > 0.0
    assert np.max(np.abs(cols["RelativeDrift"])) < 1e-6
    np.testing.assert_allclose(point_array(cloth, "Pinned"), 0.0)


def test_pinned_array_holds_points_in_place():
    plane = vtkPlaneSource()
    plane.SetResolution(6, 6)
    plane.SetOrigin(0, 0, 0)
    plane.SetPoint1(0.6, 0, 0)
    plane.SetPoint2(0, 0.6, 0)
    from vtkmodules.vtkFiltersCore import vtkTriangleFilter
    tri = vtkTriangleFilter()
    tri.SetInputConnection(plane.GetOutputPort())
    tri.Update()
    mesh = vtkPolyData()
    mesh.DeepCopy(tri.GetOutput())
    x0 = points(mesh)
    pinned = (x0[:, 1] > 0.59).astype(np.float64)  # the top row
    a = numpy_to_vtk(pinned, deep=1)
    a.SetName("Pinned")
    mesh.GetPointData().AddArray(a)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, mesh)
    f.SetTimeStep(5e-4)
    f.SetSubsteps(20)
    f.SetNumberOfFrames(10)
    cloth, _ = update_frame(f, 10)
    x = points(cloth)
    top = pinned > 0
    np.testing.assert_array_equal(x[top], x0[top])
    assert np.min(x0[~top, 2] - x[~top, 2]) > 1e-3  # everything else fell
    np.testing.assert_array_equal(point_array(cloth, "Pinned"), pinned)
    np.testing.assert_array_equal(point_array(cloth, "Velocity")[top], 0.0)
    assert field_string(cloth, "Status") == "ok"


def test_obstacles_keep_the_cloth_outside():
    sphere = vtkSphereSource()
    sphere.SetCenter(0.3, 0.3, -0.35)
    sphere.SetRadius(0.2)
    sphere.SetThetaResolution(32)
    sphere.SetPhiResolution(32)
    f = small_cloth(Resolution=(9, 9), Size=(0.6, 0.6), NumberOfFrames=24, TimeStep=1e-3, Substeps=25,
                    Thickness=0.005, Sphere=1, SphereCenter=(0.3, 0.3, -0.3), SphereRadius=0.1,
                    GroundPlane=1, GroundOrigin=(0, 0, -0.45), GroundNormal=(0, 0, 2), Pins=0)
    f.AddInputConnection(1, sphere.GetOutputPort())
    cloth, _ = update_frame(f, 24)
    x = points(cloth)
    assert field_string(cloth, "Status") == "ok"
    assert np.min(np.linalg.norm(x - [0.3, 0.3, -0.3], axis=1)) >= 0.1 + 0.005 - 1e-9
    assert np.min(x[:, 2]) >= -0.45 + 0.005 - 1e-9
    # The mesh sphere (faceted, inscribed in radius 0.2) keeps the vertices out of its inscribed ball.
    assert np.min(np.linalg.norm(x - [0.3, 0.3, -0.35], axis=1)) >= 0.2 * math.cos(math.pi / 32) ** 2 - 1e-6
    assert np.min(x[:, 2]) < -0.3  # the cloth did fall onto the obstacles


def test_contact_work_keeps_the_total_flat_when_the_cloth_lands():
    """RK4, a cloth falling edge first onto a tilted ground: Total, which books the ContactWork of
    the collision projection, stays flat across the landing; leaving ContactWork out it would move
    by far more (the projection's lift and the stretch of the springs at the edge)."""
    f = small_cloth(Pins=0, NumberOfFrames=30, TimeStep=5e-4, Substeps=20, Thickness=0.005, GroundPlane=1,
                    GroundOrigin=(0, 0, -0.05), GroundNormal=(0.3, 0, 1))
    f.SetIntegratorToRK4()
    cloth, table = update_frame(f, 30)
    assert field_string(cloth, "Status") == "ok"
    cols = table_columns(table)
    assert np.all(cols["PinWork"] == 0.0)
    touched = np.nonzero(cols["ContactWork"] != 0.0)[0]
    assert touched.size > 0 and touched[0] > 1, touched
    k0 = touched[0] - 1  # the last frame before the first contact
    booked = np.max(np.abs(cols["Total"][k0:] - cols["Total"][k0]))
    unbooked = np.max(np.abs(cols["Total"][k0:] + cols["ContactWork"][k0:] - cols["Total"][k0]))
    assert cols["ContactWork"][-1] > 0.0
    assert 10.0 * booked < unbooked, (booked, unbooked)
    parts = (cols["Kinetic"] + cols["StructuralPotential"] + cols["ShearPotential"] + cols["BendPotential"]
             + cols["GravityPotential"] + cols["Dissipated"] - cols["WindWork"] - cols["ContactWork"] - cols["PinWork"])
    np.testing.assert_allclose(cols["Total"], parts, rtol=0, atol=1e-12)


def test_huge_explicit_euler_step_diverges_and_earlier_frames_stay_valid():
    f = small_cloth(TimeStep=4e-3, Substeps=5)
    f.SetIntegratorToExplicitEuler()
    cloth, table = update_frame(f, 20)
    status = field_string(cloth, "Status")
    assert status.startswith("diverged at step "), status
    assert f.GetStatus() == status
    shown = cloth.GetFieldData().GetArray("Frame").GetValue(0)
    assert 0 < shown < 20
    assert table.GetNumberOfRows() == shown + 1
    assert np.all(np.isfinite(points(cloth)))
    assert all(np.all(np.isfinite(v)) for v in table_columns(table).values())
    early, _ = update_frame(f, 1)
    assert field_string(early, "Status") == "ok"
    assert np.all(np.isfinite(points(early)))


def test_comparison_runs_each_integrator_from_one_initial_state():
    c = animkit.vtkMassSpringClothComparison()
    c.SetResolution(5, 4)
    c.SetSize(0.4, 0.3)
    c.SetTimeStep(2e-3)
    c.SetSubsteps(10)
    c.SetNumberOfFrames(10)
    c.UpdateInformation()
    c.UpdateTimeStep(0.2)
    blocks = c.GetOutputDataObject(0)
    names = [blocks.GetMetaData(i).Get(vtkCompositeDataSet.NAME()) for i in range(blocks.GetNumberOfBlocks())]
    assert names == ["ExplicitEuler", "SymplecticEuler", "RK4", "ImplicitEuler", "LocalGlobal"]
    table = c.GetOutputDataObject(1)
    cols = table_columns(table)
    assert table.GetNumberOfRows() == 11
    for name in names:
        for col in ENERGY_COLUMNS[1:]:
            assert col + "_" + name in cols, col + "_" + name
    assert table.GetNumberOfColumns() == 1 + 5 * (len(ENERGY_COLUMNS) - 1)
    statuses = table.GetFieldData().GetAbstractArray("Status")
    assert statuses.GetNumberOfValues() == 5
    # Explicit Euler at this step diverges: NaN after its last valid frame, the others go on.
    assert statuses.GetValue(0).startswith("diverged")
    assert np.isnan(cols["Total_ExplicitEuler"][-1])
    assert np.all(np.isfinite(cols["Total_SymplecticEuler"]))

    # The SymplecticEuler block equals vtkMassSpringCloth run alone on the same scene.
    single = animkit.vtkMassSpringCloth()
    single.SetResolution(5, 4)
    single.SetSize(0.4, 0.3)
    single.SetTimeStep(2e-3)
    single.SetSubsteps(10)
    single.SetNumberOfFrames(10)
    cloth, alone = update_frame(single, 10)
    np.testing.assert_array_equal(points(blocks.GetBlock(1)), points(cloth))
    np.testing.assert_array_equal(cols["Total_SymplecticEuler"], table_columns(alone)["Total"])

    c.CompareExplicitEulerOff()
    c.CompareImplicitEulerOff()
    c.CompareLocalGlobalOff()
    c.UpdateTimeStep(0.1)
    blocks = c.GetOutputDataObject(0)
    assert blocks.GetNumberOfBlocks() == 2
    assert c.GetOutputDataObject(1).GetNumberOfColumns() == 1 + 2 * (len(ENERGY_COLUMNS) - 1)


# ---- bad input: an error naming the problem, an empty output, no crash -------------------------


def run_expecting_error(f, expected):
    errors = ErrorObserver(f, executive=True)
    cloth, table = update_frame(f, 2)
    assert expected in errors.text(), errors.text()
    assert cloth.GetNumberOfPoints() == 0
    assert table.GetNumberOfRows() == 0
    return errors


def square(extra_cells=None, quads=False):
    xyz = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    polys = [(0, 1, 2, 3)] if quads else [(0, 1, 2), (0, 2, 3)]
    return polydata(xyz, polys=polys)


def test_error_polygon_that_is_not_a_triangle():
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, square(quads=True))
    run_expecting_error(f, "input cell 0 is a polygon with 4 points; only triangles and lines are accepted")


def test_error_vertex_cells():
    pd = square()
    verts = vtkCellArray()
    verts.InsertNextCell(1, (0,))
    pd.SetVerts(verts)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, pd)
    run_expecting_error(f, "the input has 1 vertex cells")


def test_error_triangle_strips():
    pd = polydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)])
    strips = vtkCellArray()
    strips.InsertNextCell(4, (0, 1, 2, 3))
    pd.SetStrips(strips)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, pd)
    run_expecting_error(f, "the input has 1 triangle strips")


def test_error_non_manifold_mesh():
    # Three triangles share the edge (0, 1).
    pd = polydata([(0, 0, 0), (1, 0, 0), (0.5, 1, 0), (0.5, -1, 0), (0.5, 0, 1)],
                  polys=[(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, pd)
    run_expecting_error(f, "non-manifold edge")


@pytest.mark.parametrize("value", [0.0, -2.0])
def test_error_non_positive_total_mass(value):
    f = small_cloth()
    f.SetMass(value)
    run_expecting_error(f, "Mass must be > 0 kg (got 0")


def test_error_non_positive_mass_array():
    pd = two_mass(0.5, 0.5, 1.0, 1.0, (0, 0, 0), (0, 0, 0))
    pd.GetPointData().GetArray("Mass").SetValue(1, -0.25)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, pd)
    run_expecting_error(f, "input point array 'Mass' has a zero or negative mass at point 1 (-0.25 kg)")


@pytest.mark.parametrize("value", [0.0, -1e-3])
def test_error_non_positive_time_step(value):
    f = small_cloth()
    f.SetTimeStep(value)
    run_expecting_error(f, "TimeStep must be > 0 s (got 0")


@pytest.mark.parametrize("setter,args,name", [
    ("SetStructuralStiffness", (math.nan,), "StructuralStiffness is not a finite number"),
    ("SetAirDamping", (math.nan,), "AirDamping is not a finite number"),
    ("SetTimeStep", (math.nan,), "TimeStep is not a finite number"),
    ("SetGravity", (0.0, math.nan, -9.81), "Gravity (0, nan, -9.81"),
    ("SetWind", (math.inf, 0.0, 0.0), "Wind (inf, 0, 0) has a component that is not a finite number"),
    ("SetSphereCenter", (math.nan, 0.0, 0.0), "SphereCenter"),
])
def test_error_nan_property(setter, args, name):
    f = small_cloth()
    getattr(f, setter)(*args)
    run_expecting_error(f, name)


def test_error_obstacle_without_triangles():
    line = vtkLineSource()
    f = small_cloth()
    f.AddInputConnection(1, line.GetOutputPort())
    run_expecting_error(f, "obstacle 0 (input port 1, connection 0) has no triangles")


def test_error_pinned_array_of_the_wrong_size():
    pd = square()
    a = numpy_to_vtk(np.array([1.0, 0.0, 0.0]), deep=1)
    a.SetName("Pinned")
    pd.GetPointData().AddArray(a)
    f = animkit.vtkMassSpringCloth()
    f.SetInputData(0, pd)
    run_expecting_error(f, "input point array 'Pinned' has 3 tuples, expected one per point (4)")


def test_error_then_recovery():
    f = small_cloth()
    f.SetMass(0.0)
    run_expecting_error(f, "Mass must be > 0")
    f.SetMass(1.0)
    cloth, table = update_frame(f, 2)
    assert cloth.GetNumberOfPoints() == 20
    assert table.GetNumberOfRows() == 3


def test_error_in_the_comparison_filter():
    c = animkit.vtkMassSpringClothComparison()
    c.SetTimeStep(0.0)
    errors = ErrorObserver(c, executive=True)
    c.UpdateInformation()
    c.UpdateTimeStep(0.0)
    assert "TimeStep must be > 0 s" in errors.text()
    assert c.GetOutputDataObject(0).GetNumberOfBlocks() == 0


# ---- the demo's files (the rendered frame needs an X display: see scripts/run-demo.sh) -----------


def test_demo_writes_a_readable_series_csv_and_plot(tmp_path):
    import csv as csvmod
    import xml.etree.ElementTree as ET

    from animkit.demos import cloth_demo
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    f = cloth_demo.make_cloth()
    assert f.GetResolution() == (40, 40)
    assert f.GetSphere() == 1 and f.GetWind()[2] > 0 and f.GetPins() == 1
    written = cloth_demo.run(str(tmp_path), quiet=True, frames=1, render=False)
    assert set(written) == {"series", "obstacle", "energy", "plot"}

    datasets = ET.parse(written["series"]).getroot().find("Collection").findall("DataSet")
    assert len(datasets) == 2
    duration = cloth_demo.SUBSTEPS * cloth_demo.TIME_STEP
    for k, d in enumerate(datasets):
        assert float(d.get("timestep")) == pytest.approx(k * duration, rel=1e-8)
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(str(tmp_path / d.get("file")))
        reader.Update()
        pd = reader.GetOutput()
        assert pd.GetNumberOfPoints() == 1600
        assert pd.GetFieldData().GetArray("Frame").GetValue(0) == k
        assert pd.GetPointData().GetArray("Force") is not None
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(written["obstacle"])
    reader.Update()
    assert reader.GetOutput().GetNumberOfPolys() > 1000

    f.SetNumberOfFrames(1)
    _, table = update_frame(f, 1)
    with open(written["energy"]) as fh:
        rows = list(csvmod.reader(fh))
    assert rows[0] == ENERGY_COLUMNS
    assert len(rows) == 3
    np.testing.assert_allclose([float(v) for v in rows[-1]],
                               [table.GetValue(1, c).ToDouble() for c in range(len(ENERGY_COLUMNS))], rtol=1e-15)
    with open(written["plot"], "rb") as fh:
        png = fh.read()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000
