"""pvpython: the plugin's "Mass-Spring Cloth" and "Mass-Spring Cloth Comparison" proxies driven
through paraview.simple. Energies and states against an independent numpy implementation of
symplectic Euler on a small grid; the two-mass exercise against the closed form of the damped
two-body spring; frame cache step counts while the animation scene steps forward; pins; a huge
explicit-Euler step that diverges while earlier frames stay valid; the XML (ranges equal the
setters' clamps, enumeration, time steps, chart hint, property groups, documentation)."""

import builtins
import math

import numpy as np
from animkit_pvtest import check, check_close, load_plugin

import animkit
from paraview import servermanager
from paraview.simple import (CreateView, Delete, GetAnimationScene, GetTimeKeeper, OutputPort,
                             ProgrammableSource, Render, SetActiveSource, Show)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet

load_plugin(globals())
SetActiveSource(None)
pxm = servermanager.ProxyManager()

ENERGY_COLUMNS = ["Time", "Kinetic", "StructuralPotential", "ShearPotential", "BendPotential",
                  "GravityPotential", "WindWork", "ContactWork", "PinWork", "Dissipated", "Total", "RelativeDrift",
                  "MaxStrain", "Iterations", "Residual"]


def fetch(proxy, time, port=0):
    """The proxy's output `port` at `time`, fetched to the client."""
    proxy.UpdatePipeline(time)
    return servermanager.Fetch(proxy, idx=port)


def points(pd):
    return vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)


def point_array(pd, name):
    return vtk_to_numpy(pd.GetPointData().GetArray(name)).astype(np.float64)


def columns(table):
    return {table.GetColumnName(c): vtk_to_numpy(table.GetColumn(c)).astype(np.float64)
            for c in range(table.GetNumberOfColumns())}


def steps_taken(proxy):
    proxy.UpdatePropertyInformation()
    return int(proxy.GetPropertyValue("NumberOfStepsTaken"))


def status_of(pd):
    return pd.GetFieldData().GetAbstractArray("Status").GetValue(0)


# ---- the XML: ranges equal the clamps, enumeration, hints, groups, documentation ---------------
for group, proxy_name, cls in (("filters", "MassSpringCloth", animkit.vtkMassSpringCloth),
                               ("filters", "MassSpringClothComparison", animkit.vtkMassSpringClothComparison),
                               ("sources", "MassSpringClothGrid", animkit.vtkMassSpringCloth)):
    definition = pxm.GetProxyDefinitionManager().GetProxyDefinition(group, proxy_name)
    check(definition is not None, "proxy filters/%s missing" % proxy_name)
    hints = definition.FindNestedElementByName("Hints")
    menu = hints.FindNestedElementByName("ShowInMenu")
    check(menu is not None and menu.GetAttribute("category") == "AnimKit", "%s: not in AnimKit menu" % proxy_name)
    views = [hints.GetNestedElement(i) for i in range(hints.GetNumberOfNestedElements())
             if hints.GetNestedElement(i).GetName() == "View"]
    check(any(v.GetAttribute("type") == "XYChartView" and v.GetAttribute("port") == "1" for v in views),
          "%s: port 1 not hinted to a line chart view" % proxy_name)
    groups = [definition.GetNestedElement(i).GetAttribute("label") for i in range(definition.GetNumberOfNestedElements())
              if definition.GetNestedElement(i).GetName() == "PropertyGroup"]
    for g in ("Springs", "Integrator", "Forces", "Collisions"):
        check(g in groups, "%s: property group %s missing (have %s)" % (proxy_name, g, groups))

    proxy = servermanager._getPyProxy(pxm.NewProxy(group, proxy_name))
    check(("Input" in proxy.ListProperties()) == (group == "filters"), "%s: Input property" % proxy_name)
    vtk_object = cls()
    checked = 0
    for name in proxy.ListProperties():
        prop = proxy.GetProperty(name)
        sm = prop.SMProperty
        doc = sm.GetDocumentation()
        check(doc is not None and len(doc.GetDescription().strip()) > 15, "%s.%s undocumented" % (proxy_name, name))
        domain = sm.GetDomain("range")
        if domain is None or sm.GetInformationOnly():
            continue
        setter = getattr(vtk_object, "Set" + name)
        n = sm.GetNumberOfElements()
        for end, value in (("min", -1e300), ("max", 1e300)):
            bound = [domain.GetMinimum(i) if end == "min" else domain.GetMaximum(i) for i in range(n)]
            is_int = sm.GetClassName() == "vtkSMIntVectorProperty"
            arg = int(-2**31 + 1) if (is_int and end == "min") else (int(2**31 - 1) if is_int else value)
            setter(*([arg] * n))
            got = getattr(vtk_object, "Get" + name)()
            got = list(got) if isinstance(got, (tuple, list)) else [got]
            check(got == bound, "%s.%s: setter clamps to %s, XML %s is %s" % (proxy_name, name, got, end, bound))
        checked += 1
    check(checked >= 20, "%s: only %d ranges checked" % (proxy_name, checked))
    Delete(proxy)

cloth = MassSpringCloth()  # noqa: F821 (defined by LoadPlugin)
entries = cloth.GetProperty("Integrator").Available
check(entries == ["Explicit Euler", "Symplectic Euler", "RK4", "Implicit Euler", "Local/Global"],
      "integrator enumeration %s" % entries)
for text, value in zip(entries, range(5)):
    cloth.Integrator = text
    cloth.UpdateVTKObjects()
    check(cloth.GetClientSideObject().GetIntegrator() == value, "Integrator %r is not %d" % (text, value))
check(cloth.GetProperty("Pins").Available == ["None", "Top Corners", "Top Edge"], "pin presets")

# ---- energies against an independent numpy symplectic Euler --------------------------------------
nx, ny, width, height, total_mass = 4, 3, 0.3, 0.2, 0.2
ks = {"Structural": 200.0, "Shear": 150.0, "Bend": 20.0}
kd = {"Structural": 0.05, "Shear": 0.03, "Bend": 0.01}
h, substeps, frames, c_air, scale = 1e-3, 10, 6, 0.3, 0.95
gravity = np.array([0.5, 0.0, -9.81])
origin = np.array([0.1, -0.2, 0.3])

cloth.Integrator = "Symplectic Euler"
cloth.Resolution = [nx, ny]
cloth.Size = [width, height]
cloth.Origin = list(origin)
cloth.Mass = total_mass
cloth.Pins = "Top Corners"
for kind in ks:
    setattr(cloth, kind + "Stiffness", ks[kind])
    setattr(cloth, kind + "Damping", kd[kind])
cloth.RestLengthScale = scale
cloth.Gravity = list(gravity)
cloth.DragCoefficient = 0.0
cloth.AirDamping = c_air
cloth.TimeStep = h
cloth.Substeps = substeps
cloth.NumberOfFrames = frames
cloth.UpdatePipelineInformation()
check_close(cloth.TimestepValues, np.arange(frames + 1) * substeps * h, 1e-15, "TimestepValues")

# The lecture's grid: vertex (i, j) at origin + (j dx, i dy, 0), index i nx + j.
n = nx * ny
x0 = np.array([[j * width / (nx - 1), i * height / (ny - 1), 0.0] for i in range(ny) for j in range(nx)]) + origin
springs = []  # (a, b, kind)
for i in range(ny):
    for j in range(nx):
        v = i * nx + j
        if j + 1 < nx:
            springs.append((v, v + 1, "Structural"))
        if i + 1 < ny:
            springs.append((v, v + nx, "Structural"))
        if i + 1 < ny and j + 1 < nx:
            springs.append((v, v + nx + 1, "Shear"))
            springs.append((v + nx, v + 1, "Shear"))
        if j + 2 < nx:
            springs.append((v, v + 2, "Bend"))
        if i + 2 < ny:
            springs.append((v, v + 2 * nx, "Bend"))
A = np.array([s[0] for s in springs])
B = np.array([s[1] for s in springs])
KIND = np.array([s[2] for s in springs])
KS = np.array([ks[k] for k in KIND])
KD = np.array([kd[k] for k in KIND])
L0 = scale * np.linalg.norm(x0[A] - x0[B], axis=1)
m = np.full(n, total_mass / n)
pinned = np.zeros(n, bool)
pinned[[(ny - 1) * nx, (ny - 1) * nx + nx - 1]] = True


def forces(x, v):
    """The lecture's damped spring force, gravity and air damping (#V by 3)."""
    d = x[A] - x[B]
    length = np.linalg.norm(d, axis=1)
    u = d / length[:, None]
    mag = KS * (length - L0) + KD * np.einsum("ij,ij->i", v[A] - v[B], u)
    f1 = -mag[:, None] * u
    f = np.zeros_like(x)
    np.add.at(f, A, f1)
    np.add.at(f, B, -f1)
    return f + m[:, None] * gravity - c_air * m[:, None] * v


def ledger(x, v):
    d = x[A] - x[B]
    length = np.linalg.norm(d, axis=1)
    e = 0.5 * KS * (length - L0) ** 2
    rate = np.einsum("ij,ij->i", v[A] - v[B], d)
    dissipation = np.sum(KD * rate ** 2 / length ** 2) + c_air * np.sum(m * np.sum(v * v, axis=1))
    return {"Kinetic": 0.5 * np.sum(m * np.sum(v * v, axis=1)),
            "StructuralPotential": e[KIND == "Structural"].sum(), "ShearPotential": e[KIND == "Shear"].sum(),
            "BendPotential": e[KIND == "Bend"].sum(), "GravityPotential": -np.sum(m * (x @ gravity)),
            "MaxStrain": np.max(np.abs(length - L0) / L0)}, dissipation


x, v = x0.copy(), np.zeros((n, 3))
rows = []
e, rate = ledger(x, v)
dissipated = 0.0
for frame in range(frames + 1):
    row = dict(e)
    row["Time"] = frame * substeps * h
    row["Dissipated"] = dissipated
    row["Total"] = row["Kinetic"] + row["StructuralPotential"] + row["ShearPotential"] + row["BendPotential"] \
        + row["GravityPotential"] + dissipated
    rows.append(row)
    if frame == frames:
        break
    for _ in range(substeps):
        a = forces(x, v) / m[:, None]
        a[pinned] = 0.0
        v = v + h * a          # v_{n+1} = v_n + a_n h
        x = x + h * v          # p_{n+1} = p_n + v_{n+1} h
        e, new_rate = ledger(x, v)
        dissipated += 0.5 * h * (rate + new_rate)  # trapezoid rule, as the ledger documents
        rate = new_rate

pd = fetch(cloth, frames * substeps * h)
table = fetch(cloth, frames * substeps * h, port=1)
check(pd.GetFieldData().GetArray("Frame").GetValue(0) == frames, "fetched the wrong frame")
check_close(points(pd), x, 1e-12, "positions after %d steps" % (frames * substeps))
check_close(point_array(pd, "Velocity"), v, 1e-10, "velocities")
check_close(point_array(pd, "Force"), forces(x, v), 1e-9, "Force array")
got = columns(table)
check(list(got) == ENERGY_COLUMNS, "energy columns %s" % list(got))
check(table.GetNumberOfRows() == frames + 1, "table has %d rows" % table.GetNumberOfRows())
for name in ("Time", "Kinetic", "StructuralPotential", "ShearPotential", "BendPotential", "GravityPotential",
             "Dissipated", "Total", "MaxStrain"):
    expected = np.array([r[name] for r in rows])
    check_close(got[name], expected, 1e-12 + 1e-10 * np.max(np.abs(expected)), "energy column %s" % name)
check_close(got["WindWork"], np.zeros(frames + 1), 0.0, "WindWork without wind")
check_close(got["ContactWork"], np.zeros(frames + 1), 0.0, "ContactWork without obstacles")
check_close(got["PinWork"], np.zeros(frames + 1), 0.0, "PinWork of fixed pins")
drift = np.abs(got["Total"] - got["Total"][0])
ratio = drift[1:] / got["RelativeDrift"][1:]
check_close(ratio, np.full(frames, ratio[0]), 1e-9 * ratio[0], "RelativeDrift = |Total - Total_0| / scale")
check(got["Dissipated"][-1] > 0.0, "damping dissipated nothing")

# ---- pinned points do not move -----------------------------------------------------------------
for preset, count in (("Top Corners", 2), ("Top Edge", nx)):
    cloth.Pins = preset
    pd = fetch(cloth, frames * substeps * h)
    pins = point_array(pd, "Pinned") > 0
    check(int(pins.sum()) == count, "%s: %d pinned points" % (preset, pins.sum()))
    check_close(points(pd)[pins], x0[pins], 0.0, "%s: pinned points moved" % preset)
    check(np.min(np.abs(points(pd)[~pins] - x0[~pins]).sum(axis=1)) > 1e-6, "%s: free points did not move" % preset)

# ---- the animation scene steps forward: one frame of steps per frame -----------------------------
cloth.Pins = "Top Corners"
cloth.NumberOfFrames = 30
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.PlayMode = "Snap To TimeSteps"
view = CreateView("RenderView")
Show(cloth, view)
scene.AnimationTime = 0.0
Render(view)
before = steps_taken(cloth)
scene.AnimationTime = cloth.TimestepValues[10]
Render(view)
check(steps_taken(cloth) - before == 10 * substeps, "frame 10 took %d steps" % (steps_taken(cloth) - before))
for _ in range(2):
    previous = steps_taken(cloth)
    scene.GoToNext()
    Render(view)
    check(steps_taken(cloth) - previous == substeps,
          "the next frame took %d steps, expected %d" % (steps_taken(cloth) - previous, substeps))
check(GetTimeKeeper().Time == cloth.TimestepValues[12], "time keeper at %s" % GetTimeKeeper().Time)
# The energy table (13 rows by now) shows in a line chart.
chart = CreateView("XYChartView")
Show(OutputPort(cloth, 1), chart)
Render(chart)
Delete(chart)
del chart
previous = steps_taken(cloth)
scene.GoToFirst()
Render(view)
check(steps_taken(cloth) == previous, "going back cost steps")

# ---- landing on the ground: Total books ContactWork and stays flat -------------------------------
SetActiveSource(None)  # a source of its own grid, not a filter of the active cloth
land = MassSpringCloth()  # noqa: F821
land.Integrator = "RK4"
land.Resolution = [5, 4]
land.Size = [0.4, 0.3]
land.Pins = "None"
land.TimeStep = 5e-4
land.Substeps = 20
land.NumberOfFrames = 30
land.Thickness = 0.005
land.GroundPlane = 1
land.GroundOrigin = [0.0, 0.0, -0.05]
land.GroundNormal = [0.3, 0.0, 1.0]
tab = columns(fetch(land, 30 * 20 * 5e-4, port=1))
touched = np.nonzero(tab["ContactWork"] != 0.0)[0]
check(touched.size > 0 and touched[0] > 1, "the cloth did not land after frame 1: %s" % touched)
k0 = touched[0] - 1
booked = np.max(np.abs(tab["Total"][k0:] - tab["Total"][k0]))
unbooked = np.max(np.abs(tab["Total"][k0:] + tab["ContactWork"][k0:] - tab["Total"][k0]))
check(10.0 * booked < unbooked, "landing: Total moved by %g J, %g J without ContactWork" % (booked, unbooked))
Delete(land)
del land

# ---- the two-mass exercise against the closed form ---------------------------------------------
m1, m2, k2, d2, l, s2, v1, v2 = 0.4, 0.6, 25.0, 0.1, 1.0, 0.7, 0.3, -0.2
two = ProgrammableSource(OutputDataSetType="vtkPolyData", Script="""
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
out = self.GetPolyDataOutput()
pts = vtkPoints()
pts.SetDataTypeToDouble()
pts.InsertNextPoint(0.0, 0.0, 0.0)
pts.InsertNextPoint(%r, 0.0, 0.0)
out.SetPoints(pts)
lines = vtkCellArray()
lines.InsertNextCell(2, (0, 1))
out.SetLines(lines)
mass = vtkDoubleArray()
mass.SetName("Mass")
mass.InsertNextValue(%r)
mass.InsertNextValue(%r)
out.GetPointData().AddArray(mass)
vel = vtkDoubleArray()
vel.SetName("Velocity")
vel.SetNumberOfComponents(3)
vel.InsertNextTuple3(%r, 0.0, 0.0)
vel.InsertNextTuple3(%r, 0.0, 0.0)
out.GetPointData().AddArray(vel)
""" % (l, m1, m2, v1, v2))
spring = MassSpringCloth(Input=two)  # noqa: F821
spring.Integrator = "RK4"
spring.TimeStep = 2e-4
spring.Substeps = 200
spring.NumberOfFrames = 25
spring.StructuralStiffness = k2
spring.StructuralDamping = d2
spring.RestLengthScale = s2
spring.Gravity = [0.0, 0.0, 0.0]
mu = m1 * m2 / (m1 + m2)
w0 = math.sqrt(k2 / mu)
zeta = d2 / (2.0 * math.sqrt(k2 * mu))
wd = w0 * math.sqrt(1.0 - zeta ** 2)
l0 = s2 * l
for k in (1, 5, 12, 25):
    t = k * 200 * 2e-4
    # mu r'' = -ks (r - l0) - kd r', r(0) = l, r'(0) = v2 - v1; the centre of mass moves uniformly.
    r = l0 + math.exp(-zeta * w0 * t) * ((l - l0) * math.cos(wd * t)
                                         + ((v2 - v1) + zeta * w0 * (l - l0)) / wd * math.sin(wd * t))
    com = m2 * l / (m1 + m2) + (m1 * v1 + m2 * v2) / (m1 + m2) * t
    pd = fetch(spring, t)
    check_close(points(pd)[:, 0], [com - m2 / (m1 + m2) * r, com + m1 / (m1 + m2) * r], 1e-9,
                "two masses at t = %g" % t)
    tab = columns(fetch(spring, t, port=1))
    check_close(tab["StructuralPotential"][-1], 0.5 * k2 * (r - l0) ** 2, 1e-9, "spring energy at t = %g" % t)

# ---- a huge explicit Euler step diverges; earlier frames stay valid ------------------------------
cloth.Integrator = "Explicit Euler"
cloth.TimeStep = 5e-3
cloth.Substeps = 4
cloth.NumberOfFrames = 40
cloth.UpdatePipelineInformation()
last = cloth.TimestepValues[-1]
pd = fetch(cloth, last)
status = status_of(pd)
check(status.startswith("diverged at step "), "Status is %r" % status)
cloth.UpdatePropertyInformation()
check(cloth.GetPropertyValue("Status") == status, "Status property %r" % cloth.GetPropertyValue("Status"))
shown = pd.GetFieldData().GetArray("Frame").GetValue(0)
check(0 < shown < 40, "shown frame %d" % shown)
check(np.all(np.isfinite(points(pd))), "non-finite points after divergence")
table = fetch(cloth, last, port=1)
check(table.GetNumberOfRows() == shown + 1, "table rows %d after divergence" % table.GetNumberOfRows())
check(builtins.all(np.all(np.isfinite(c)) for c in columns(table).values()), "non-finite energies")
early = fetch(cloth, cloth.TimestepValues[1])
check(status_of(early) == "ok", "frame 1 reports %r" % status_of(early))
check(np.all(np.isfinite(points(early))) and np.max(np.abs(points(early) - x0)) < 0.1, "frame 1 is not valid")

# ---- the Sources-menu form of the grid: same class, same result as the filter without input -----
SetActiveSource(None)
grid = MassSpringClothGrid(Resolution=[5, 4], NumberOfFrames=3)  # noqa: F821
SetActiveSource(None)  # else paraview.simple makes the active grid the twin's input
twin = MassSpringCloth(Resolution=[5, 4], NumberOfFrames=3)  # noqa: F821
check_close(points(fetch(grid, 0.06)), points(fetch(twin, 0.06)), 0.0, "grid source against the filter")
Delete(twin)
Delete(grid)

# ---- side by side -----------------------------------------------------------------------------
SetActiveSource(None)
compare = MassSpringClothComparison()  # noqa: F821
compare.Resolution = [6, 6]
compare.TimeStep = 1e-3
compare.Substeps = 10
compare.NumberOfFrames = 8
blocks = fetch(compare, 0.08)
names = [blocks.GetMetaData(i).Get(vtkCompositeDataSet.NAME()) for i in range(blocks.GetNumberOfBlocks())]
check(names == ["ExplicitEuler", "SymplecticEuler", "RK4", "ImplicitEuler", "LocalGlobal"], "blocks %s" % names)
table = columns(fetch(compare, 0.08, port=1))
check(len(table["Time"]) == 9, "comparison table rows")
for name in names:
    check("Total_" + name in table and "RelativeDrift_" + name in table, "columns of %s" % name)
check(np.max(np.abs(table["RelativeDrift_RK4"])) < 1e-3, "RK4 drift %g" % np.max(np.abs(table["RelativeDrift_RK4"])))
print("cloth proxies ok")
