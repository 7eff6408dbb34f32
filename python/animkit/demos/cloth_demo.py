"""The cloth demo: a 40 x 40 flag pinned at its two top corners, in gravity and a gusty wind that
presses it against a sphere.

``/usr/bin/python3 -m animkit demo cloth --out DIR`` writes

- ``cloth.pvd`` with ``cloth/cloth_NNNN.vtp``: the cloth at every frame (open in ParaView, press
  play), with the point arrays Velocity, Force, Pinned and the cell arrays Strain, EnergyDensity;
- ``sphere.vtp``: the obstacle, for display;
- ``energy.csv``: the energy ledger, one row per frame (the filter's energy table);
- ``energy.png``: the energies against time (matplotlib);
- ``cloth.png``: a rendered frame (VTK; needs an X display, which ``scripts/run-demo.sh`` provides
  with xvfb-run).

The scene: y is up (gravity (0, -9.81, 0)), the flag spans x, y in [0, 1] at z = 0 and hangs from
its corners (0, 1, 0) and (1, 1, 0); the wind blows mostly along +z at 3 m/s with 30 % gusts at
0.7 Hz; a sphere of radius 0.2 m stands 0.35 m in front of the flag. Symplectic Euler with
h = 0.2 ms (stable for these springs: h is well below 2 / omega_max), 3 s at 30 frames per second.
"""

import csv
import os

import numpy as np

import animkit
from animkit.progress import ProgressBar

RESOLUTION = 40
FRAMES = 90            # 3 s at 30 frames per second
SUBSTEPS = 167         # steps per frame
TIME_STEP = 1.0 / (30.0 * SUBSTEPS)
SPHERE_CENTER = (0.5, 0.45, 0.35)
SPHERE_RADIUS = 0.2


def make_cloth():
    """The demo's vtkMassSpringCloth (a source: no input)."""
    f = animkit.vtkMassSpringCloth()
    f.SetResolution(RESOLUTION, RESOLUTION)
    f.SetSize(1.0, 1.0)
    f.SetPinsToTopCorners()
    f.SetMass(0.4)
    f.SetIntegratorToSymplecticEuler()
    f.SetTimeStep(TIME_STEP)
    f.SetSubsteps(SUBSTEPS)
    f.SetNumberOfFrames(FRAMES)
    f.SetStructuralStiffness(2000.0)
    f.SetShearStiffness(500.0)
    f.SetBendStiffness(50.0)
    f.SetStructuralDamping(0.1)
    f.SetShearDamping(0.05)
    f.SetBendDamping(0.02)
    f.SetGravity(0.0, -9.81, 0.0)
    f.SetWind(0.5, 0.0, 3.0)
    f.SetDragCoefficient(1.0)
    f.SetGustAmplitude(0.3)
    f.SetGustFrequency(0.7)
    f.SetSphere(1)
    f.SetSphereCenter(*SPHERE_CENTER)
    f.SetSphereRadius(SPHERE_RADIUS)
    f.SetThickness(0.01)
    f.SetFriction(0.3)
    return f


def write_pvd(path, entries):
    """A ParaView collection file listing (time, relative file) entries."""
    with open(path, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n')
        for t, name in entries:
            out.write('    <DataSet timestep="%.9g" part="0" file="%s"/>\n' % (t, name))
        out.write("  </Collection>\n</VTKFile>\n")


def write_energy_csv(path, table):
    names = [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())]
    with open(path, "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(names)
        for r in range(table.GetNumberOfRows()):
            w.writerow([repr(table.GetValue(r, c).ToDouble()) for c in range(len(names))])


def plot_energy(path, table, status):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from vtkmodules.util.numpy_support import vtk_to_numpy

    col = {table.GetColumnName(c): vtk_to_numpy(table.GetColumn(c)).astype(float)
           for c in range(table.GetNumberOfColumns())}
    t = col["Time"]
    springs = col["StructuralPotential"] + col["ShearPotential"] + col["BendPotential"]
    gravity = col["GravityPotential"] - col["GravityPotential"][0]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1.3]})
    top.plot(t, col["Kinetic"], label="kinetic")
    top.plot(t, springs, label="springs (structural + shear + bend)")
    top.plot(t, gravity, label="gravity (relative to t = 0)")
    top.plot(t, col["WindWork"], label="work done by the wind")
    top.plot(t, col["ContactWork"], label="work done by the obstacles (contact projection)")
    if np.any(col["PinWork"] != 0.0):  # the demo's pins are fixed: they do no work
        top.plot(t, col["PinWork"], label="work done by driven pins")
    top.plot(t, col["Dissipated"], label="dissipated (damping, friction)")
    top.plot(t, col["Total"] - col["Total"][0], "k--", label="ledger total - total(0)")
    top.set_ylabel("energy (J)")
    top.set_title("Mass-spring flag, %d x %d, symplectic Euler, h = %.2g ms (%s)"
                  % (RESOLUTION, RESOLUTION, TIME_STEP * 1e3, status))
    top.grid(True, alpha=0.3)
    top.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    bottom.semilogy(t[1:], np.maximum(col["RelativeDrift"][1:], 1e-16), color="tab:red")
    bottom.set_ylabel("relative drift")
    bottom.set_xlabel("time (s)")
    bottom.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def render_frame(path, cloth, sphere, camera_position=(2.6, 1.25, 1.9)):
    """Renders the cloth (coloured by its displacement out of its initial plane), its pins and the
    sphere to a PNG."""
    import vtkmodules.vtkInteractionStyle  # noqa: F401
    import vtkmodules.vtkRenderingFreeType  # noqa: F401
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    from vtkmodules.vtkCommonCore import vtkLookupTable, vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkArrayCalculator, vtkGlyph3D, vtkPolyDataNormals
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                             vtkRenderWindow, vtkWindowToImageFilter)

    offset = vtkArrayCalculator()
    offset.SetInputData(cloth)
    offset.AddCoordinateScalarVariable("z", 2)
    offset.SetFunction("z")
    offset.SetResultArrayName("Offset")
    normals = vtkPolyDataNormals()
    normals.SetInputConnection(offset.GetOutputPort())
    normals.SplittingOff()
    normals.ConsistencyOn()
    normals.Update()
    zmin, zmax = normals.GetOutput().GetPointData().GetArray("Offset").GetRange()
    zmax = max(zmax, zmin + 1e-6)

    # A cool-to-warm diverging map (Moreland) through 5 control colours.
    ctf = vtkColorTransferFunction()
    ctf.SetColorSpaceToDiverging()
    ctf.AddRGBPoint(zmin, 0.230, 0.299, 0.754)
    ctf.AddRGBPoint(zmax, 0.706, 0.016, 0.150)
    lut = vtkLookupTable()
    lut.SetNumberOfTableValues(256)
    lut.SetTableRange(zmin, zmax)
    for i in range(256):
        r, g, b = ctf.GetColor(zmin + (zmax - zmin) * i / 255.0)
        lut.SetTableValue(i, r, g, b, 1.0)
    cloth_mapper = vtkPolyDataMapper()
    cloth_mapper.SetInputConnection(normals.GetOutputPort())
    cloth_mapper.SetScalarModeToUsePointFieldData()
    cloth_mapper.SelectColorArray("Offset")
    cloth_mapper.SetLookupTable(lut)
    cloth_mapper.SetScalarRange(zmin, zmax)
    cloth_mapper.ScalarVisibilityOn()
    cloth_actor = vtkActor()
    cloth_actor.SetMapper(cloth_mapper)
    cloth_actor.GetProperty().SetAmbient(0.25)
    cloth_actor.GetProperty().SetDiffuse(0.75)
    cloth_actor.GetProperty().SetSpecular(0.2)
    cloth_actor.GetProperty().SetSpecularPower(20)
    edges = vtkActor()
    edge_mapper = vtkPolyDataMapper()
    edge_mapper.SetInputData(cloth)
    edge_mapper.ScalarVisibilityOff()
    edges.SetMapper(edge_mapper)
    edges.GetProperty().SetRepresentationToWireframe()
    edges.GetProperty().SetColor(0.15, 0.15, 0.2)
    edges.GetProperty().SetOpacity(0.12)
    edges.GetProperty().LightingOff()

    # The pinned vertices as small red balls.
    pins = vtkPoints()
    flags = cloth.GetPointData().GetArray("Pinned")
    for i in range(cloth.GetNumberOfPoints()):
        if flags.GetValue(i):
            pins.InsertNextPoint(cloth.GetPoint(i))
    pin_cloud = vtkPolyData()
    pin_cloud.SetPoints(pins)
    ball = vtkSphereSource()
    ball.SetRadius(0.018)
    ball.SetThetaResolution(16)
    ball.SetPhiResolution(12)
    glyphs = vtkGlyph3D()
    glyphs.SetInputData(pin_cloud)
    glyphs.SetSourceConnection(ball.GetOutputPort())
    glyphs.ScalingOff()
    pin_mapper = vtkPolyDataMapper()
    pin_mapper.SetInputConnection(glyphs.GetOutputPort())
    pin_actor = vtkActor()
    pin_actor.SetMapper(pin_mapper)
    pin_actor.GetProperty().SetColor(0.8, 0.1, 0.1)

    sphere_mapper = vtkPolyDataMapper()
    sphere_mapper.SetInputData(sphere)
    sphere_actor = vtkActor()
    sphere_actor.SetMapper(sphere_mapper)
    sphere_actor.GetProperty().SetColor(0.85, 0.8, 0.7)
    sphere_actor.GetProperty().SetSpecular(0.4)
    sphere_actor.GetProperty().SetSpecularPower(30)

    bar = vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("offset z (m)")
    bar.SetNumberOfLabels(4)
    bar.SetWidth(0.08)
    bar.SetHeight(0.45)
    bar.SetPosition(0.9, 0.3)
    bar.GetTitleTextProperty().SetColor(0.1, 0.1, 0.1)
    bar.GetLabelTextProperty().SetColor(0.1, 0.1, 0.1)
    bar.GetTitleTextProperty().SetFontSize(14)
    bar.UnconstrainedFontSizeOn()

    renderer = vtkRenderer()
    renderer.SetBackground(0.93, 0.95, 0.98)
    renderer.SetBackground2(0.72, 0.78, 0.88)
    renderer.GradientBackgroundOn()
    renderer.AddActor(cloth_actor)
    renderer.AddActor(edges)
    renderer.AddActor(sphere_actor)
    renderer.AddActor(pin_actor)
    renderer.AddActor2D(bar)
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(0.5, 0.45, 0.2)
    camera.SetPosition(*camera_position)
    camera.SetViewUp(0.0, 1.0, 0.0)
    camera.SetViewAngle(26)
    renderer.ResetCameraClippingRange()

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(1000, 800)
    window.SetMultiSamples(8)
    window.AddRenderer(renderer)
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    window.Finalize()


def run(out_dir, quiet=False, frames=FRAMES, render=True):
    """Simulates the scene for `frames` frames and writes the files (the rendered frame only when
    `render`); returns {what: path}."""
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    os.makedirs(os.path.join(out_dir, "cloth"), exist_ok=True)
    cloth = make_cloth()
    cloth.SetNumberOfFrames(frames)
    cloth.UpdateInformation()
    duration = SUBSTEPS * TIME_STEP
    def write_vtp(data, path):
        # Inline binary, not appended: this VTK's XML parser misreads some appended-data files.
        writer = vtkXMLPolyDataWriter()
        writer.SetDataModeToBinary()
        writer.SetCompressorTypeToZLib()
        writer.SetInputData(data)
        writer.SetFileName(path)
        writer.Write()

    entries = []
    with ProgressBar(frames * SUBSTEPS, "cloth demo, %d frames" % frames, enabled=not quiet) as bar:
        for k in range(frames + 1):
            # Each request continues from the cached previous frame: one frame of steps.
            cloth.UpdateTimeStep(k * duration)
            name = "cloth/cloth_%04d.vtp" % k
            write_vtp(cloth.GetOutput(), os.path.join(out_dir, name))
            entries.append((k * duration, name))
            bar.update(cloth.GetNumberOfStepsTaken())
    status = cloth.GetOutput().GetFieldData().GetAbstractArray("Status").GetValue(0)
    table = cloth.GetOutputDataObject(1)
    written = {}
    written["series"] = os.path.join(out_dir, "cloth.pvd")
    write_pvd(written["series"], entries)

    sphere = vtkSphereSource()
    sphere.SetCenter(*SPHERE_CENTER)
    sphere.SetRadius(SPHERE_RADIUS)
    sphere.SetThetaResolution(64)
    sphere.SetPhiResolution(48)
    sphere.Update()
    written["obstacle"] = os.path.join(out_dir, "sphere.vtp")
    write_vtp(sphere.GetOutput(), written["obstacle"])

    written["energy"] = os.path.join(out_dir, "energy.csv")
    write_energy_csv(written["energy"], table)
    written["plot"] = os.path.join(out_dir, "energy.png")
    plot_energy(written["plot"], table, status)
    if render:
        written["frame"] = os.path.join(out_dir, "cloth.png")  # the last frame
        render_frame(written["frame"], cloth.GetOutput(), sphere.GetOutput())
    return written
