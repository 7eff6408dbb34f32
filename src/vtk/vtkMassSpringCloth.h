/**
 * @class vtkMassSpringCloth
 * @brief Time-aware mass-spring cloth simulation (the lecture's mass-spring system) with an
 * energy table, obstacles and five integrators.
 *
 * A source when input port 0 is empty: a regular grid of Resolution vertices spanning Size
 * (metres) in the plane z = Origin[2], x in [Origin[0], Origin[0] + Size[0]], y in
 * [Origin[1], Origin[1] + Size[1]], with structural, shear and bend springs and the Pins preset
 * ("top" is the edge y = Origin[1] + Size[1]).
 * A filter when port 0 has polydata: its triangles become cloth (one structural spring per edge,
 * one bend spring across each interior edge, area-weighted masses), or its lines become springs
 * (structural, each segment of a polyline one spring: ropes, nets, the two-mass exercise). Optional
 * point arrays of the input: `Mass` (kg, replaces the total Mass), `Velocity` (m/s, initial
 * velocity), `Pinned` (non-zero = fixed). Pin presets apply to the grid only.
 * Input port 1 (optional, repeatable): triangle meshes used as static obstacles (polygons and
 * strips are triangulated), in addition to the GroundPlane and Sphere obstacles.
 * The scene, time-stepping and obstacle properties (TimeStep, Substeps, stiffnesses, Gravity,
 * Wind, GroundPlane, Sphere, Resolution, Pins, ...) are those of vtkMassSpringClothBase, shared
 * with vtkMassSpringClothComparison; Integrator, ComputeForce and ComputeCellDiagnostics are
 * this filter's own.
 *
 * Output port 0: the cloth at the requested time (double points), with point arrays `Velocity`
 * (m/s), `Force` (N: springs, gravity, wind, air damping; unless ComputeForce is off), `Pinned`
 * (1 = pinned), cell arrays `Strain` ((l - l0)/l0) and `EnergyDensity` (unless
 * ComputeCellDiagnostics is off), and field data `Status` ("ok" or "diverged at step
 * k (t = ...): cause"), `Frame`, `Time` (s) and `StepsTaken`. The cells are the cloth's triangles
 * (grid or triangle input: Strain = the edge strain of largest magnitude, EnergyDensity in J/m^2
 * of rest area) or one 2-point line per spring (line input: the spring's strain, EnergyDensity in
 * J/m of rest length); see animkit::cloth::ElementDiagnostics. Point arrays of the input pass
 * through.
 * The output reuses its point, cell and point-data arrays from frame to frame when nothing else
 * holds them (the cells are built once per scene); an array that a consumer still holds (a
 * shallow copy, a cached time step, a Python reference) is never overwritten.
 * Output port 1: a vtkTable with one row per output frame from 0 up to the requested one, columns
 * Time (s), Kinetic, StructuralPotential, ShearPotential, BendPotential, GravityPotential, WindWork,
 * ContactWork (energy the obstacles put in by moving vertices out of them: the change of the spring
 * and gravity potentials by each step's collision projection, accumulated; the kinetic energy the
 * contacts remove is in Dissipated), PinWork (work of driven pins, accumulated; 0 here, the filter's
 * pins are fixed), Dissipated, Total (J; Total = Kinetic + potentials + Dissipated - WindWork -
 * ContactWork - PinWork, conserved by the exact motion: what it changes by is the integrator's
 * error), RelativeDrift, MaxStrain, Iterations (solver iterations summed over the frame's steps)
 * and Residual (largest final residual among them).
 *
 * Time: frame k is the state at t_k = k * Substeps * TimeStep, k = 0..NumberOfFrames, advertised
 * as TIME_STEPS and TIME_RANGE. A request for time t shows the last frame with t_k <= t (no time
 * request: frame 0). Frames are cached: a request for a later frame continues from the last
 * cached state (cost: the missing frames' steps), an earlier frame is served from the cache, and
 * any property or input change discards the cache (settings are compared by value, so toggling
 * the abort flags keeps it; NumberOfFrames only limits the run and keeps it too). The inputs are
 * static: they are requested without a time (a time-dependent input is read at its first time). When the run diverges, later requests show the last valid frame with
 * the divergence in `Status`; the earlier frames stay valid and report "ok". Progress is reported
 * during the steps; AbortExecute is honoured between steps (a partly computed frame is dropped and
 * replayed from t = 0 by the next request that needs it).
 *
 * In parallel (pvbatch) the filter runs on piece 0 only; the simulation is not distributed.
 * Errors (bad cells, non-manifold meshes, non-positive mass or time step, NaN properties,
 * obstacles without triangles, input arrays of the wrong size) are reported with vtkErrorMacro
 * and give empty output.
 */
#ifndef vtkMassSpringCloth_h
#define vtkMassSpringCloth_h

#include "AnimKitFiltersModule.h"
#include "vtkMassSpringClothBase.h"

class ANIMKITFILTERS_EXPORT vtkMassSpringCloth : public vtkMassSpringClothBase
{
public:
  static vtkMassSpringCloth* New();
  vtkTypeMacro(vtkMassSpringCloth, vtkMassSpringClothBase);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Integrators (values of the Integrator property).
  vtkMassSpringClothIntegratorTypesMacro();

  ///@{
  /// Time integrator (default SymplecticEuler).
  vtkSetClampMacro(Integrator, int, EXPLICIT_EULER, LOCAL_GLOBAL);
  vtkGetMacro(Integrator, int);
  void SetIntegratorToExplicitEuler() { this->SetIntegrator(EXPLICIT_EULER); }
  void SetIntegratorToSymplecticEuler() { this->SetIntegrator(SYMPLECTIC_EULER); }
  void SetIntegratorToRK4() { this->SetIntegrator(RK4); }
  void SetIntegratorToImplicitEuler() { this->SetIntegrator(IMPLICIT_EULER); }
  void SetIntegratorToLocalGlobal() { this->SetIntegrator(LOCAL_GLOBAL); }
  ///@}

  ///@{
  /// Whether the cloth output carries the point array Force (default on). Force costs one extra
  /// evaluation of the forces per output frame (springs, gravity, wind and air damping at the
  /// frame's state); turn it off when only the motion is wanted. Only the output changes: the
  /// cached frames are kept.
  vtkSetMacro(ComputeForce, vtkTypeBool);
  vtkGetMacro(ComputeForce, vtkTypeBool);
  vtkBooleanMacro(ComputeForce, vtkTypeBool);
  ///@}

  ///@{
  /// Whether the cloth output carries the cell arrays Strain and EnergyDensity (default on).
  /// They cost a pass over the springs and the cells per output frame. Only the output changes:
  /// the cached frames are kept.
  vtkSetMacro(ComputeCellDiagnostics, vtkTypeBool);
  vtkGetMacro(ComputeCellDiagnostics, vtkTypeBool);
  vtkBooleanMacro(ComputeCellDiagnostics, vtkTypeBool);
  ///@}

  /// Where the last RequestData spent its time (s): { steps (wall clock), copies of states into
  /// the frame cache (wall), output (cloth and energy table, wall), then the same three as
  /// process CPU time (all threads) }. The steps include the progress reports and abort checks;
  /// a request served from the cache takes no steps and copies nothing (cache times 0). For
  /// profiling and benchmarks.
  vtkGetVector6Macro(LastRequestTimes, double);

protected:
  vtkMassSpringCloth();
  ~vtkMassSpringCloth() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  /// The one Integrator.
  bool SelectIntegrators(std::vector<int>& integrators) override;
  /// Drops the kept output arrays of the previous scene.
  void SceneChanged() override;
  /// Advances the frame cache, timing the steps and the copies (LastRequestTimes).
  bool AdvanceTo(int k) override;
  /// The cloth (polydata) and the energy table of frame k, timed (LastRequestTimes).
  void FillOutputs(int k, vtkDataObject* output, vtkTable* table) override;

  int Integrator;
  vtkTypeBool ComputeForce;
  vtkTypeBool ComputeCellDiagnostics;
  double LastRequestTimes[6];

private:
  vtkMassSpringCloth(const vtkMassSpringCloth&) = delete;
  void operator=(const vtkMassSpringCloth&) = delete;

  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
