/**
 * @class vtkMassSpringClothBase
 * @brief Abstract base of the time-aware mass-spring cloth filters (vtkMassSpringCloth,
 * vtkMassSpringClothComparison): the scene and time-stepping properties they share, their two
 * input ports and two output ports, the advertised output times, and the scene built from the
 * properties and inputs.
 *
 * The scene: a regular grid of Resolution vertices spanning Size (m) from Origin with the Pins
 * preset when input port 0 is empty, else the cloth of the port 0 polydata (triangles or lines,
 * optional point arrays Mass, Velocity, Pinned; see vtkMassSpringCloth), with the triangle meshes
 * of input port 1 and the GroundPlane and Sphere obstacles. Time: frame k is the state at
 * t_k = k * Substeps * TimeStep, k = 0..NumberOfFrames, advertised as TIME_STEPS and TIME_RANGE
 * on both output ports. The inputs are requested whole (piece 0 of 1) and without a time.
 * Port 1's energy table books the obstacles' work (ContactWork: the potential energy each step's
 * collision projection adds) and the pins' work (PinWork, 0 for the fixed pins of these scenes) in
 * its Total (columns: see vtkMassSpringCloth, animkit::cloth::EnergyRecord).
 *
 * The scene and one frame cache per integrator are kept between requests and rebuilt only when a
 * setting that changes the simulated frames (compared by value, so toggling the abort flags keeps
 * them; NumberOfFrames only limits the run and keeps them too), the integrators, or the MTime of
 * an input data object changed (UpdateScene). RequestData runs each request for both filters;
 * the subclasses supply the integrators (SelectIntegrators), the stepping (AdvanceTo) and their
 * outputs (FillOutputs).
 */
#ifndef vtkMassSpringClothBase_h
#define vtkMassSpringClothBase_h

#include "AnimKitFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <vector> // for the integrators of SelectIntegrators and UpdateScene

// The properties that vtkMassSpringAnalysis (a vtkObject, not an algorithm) shares with the cloth
// filters, declared once here for the base and for the analysis: each macro declares a group of
// Set/Get methods (public), vtkMassSpringClothSharedMembersMacro their data members with the
// defaults (protected). The setters clamp to the ranges given.

/// The integrators, in the order of animkit::cloth::IntegratorType: EXPLICIT_EULER (the lecture's
/// v += a h, p += v h), SYMPLECTIC_EULER (v += a h, p += v_new h), RK4, IMPLICIT_EULER,
/// LOCAL_GLOBAL (Liu, Bargteil, O'Brien, Kavan 2013).
#define vtkMassSpringClothIntegratorTypesMacro()                                                    \
  enum IntegratorTypes                                                                              \
  {                                                                                                 \
    EXPLICIT_EULER = 0,                                                                             \
    SYMPLECTIC_EULER = 1,                                                                           \
    RK4 = 2,                                                                                        \
    IMPLICIT_EULER = 3,                                                                             \
    LOCAL_GLOBAL = 4                                                                                \
  }

/// Iterations: Newton and local/global iterations per step, in [1, 10000] (default 10).
/// Tolerance: relative tolerance of the implicit solvers, in [0, 1] (default 1e-10).
#define vtkMassSpringClothSolverPropertiesMacro()                                                   \
  vtkSetClampMacro(Iterations, int, 1, 10000);                                                      \
  vtkGetMacro(Iterations, int);                                                                     \
  vtkSetClampMacro(Tolerance, double, 0.0, 1.0);                                                    \
  vtkGetMacro(Tolerance, double)

/// StructuralStiffness, ShearStiffness, BendStiffness: spring stiffness ks (N/m), in [0, 1e9]
/// (defaults 1000, 1000, 100).
/// StructuralDamping, ShearDamping, BendDamping: spring damping kd (N s/m), in [0, 1e6]
/// (defaults 0).
/// RestLengthScale: rest length = initial length * RestLengthScale, in [0.01, 100] (< 1
/// pre-tensions; default 1).
/// Mass: total mass (kg) when the input has no Mass array, in [0, 1e9]; must be > 0 (default 1).
#define vtkMassSpringClothSpringPropertiesMacro()                                                   \
  vtkSetClampMacro(StructuralStiffness, double, 0.0, 1e9);                                          \
  vtkGetMacro(StructuralStiffness, double);                                                         \
  vtkSetClampMacro(ShearStiffness, double, 0.0, 1e9);                                               \
  vtkGetMacro(ShearStiffness, double);                                                              \
  vtkSetClampMacro(BendStiffness, double, 0.0, 1e9);                                                \
  vtkGetMacro(BendStiffness, double);                                                               \
  vtkSetClampMacro(StructuralDamping, double, 0.0, 1e6);                                            \
  vtkGetMacro(StructuralDamping, double);                                                           \
  vtkSetClampMacro(ShearDamping, double, 0.0, 1e6);                                                 \
  vtkGetMacro(ShearDamping, double);                                                                \
  vtkSetClampMacro(BendDamping, double, 0.0, 1e6);                                                  \
  vtkGetMacro(BendDamping, double);                                                                 \
  vtkSetClampMacro(RestLengthScale, double, 0.01, 100.0);                                           \
  vtkGetMacro(RestLengthScale, double);                                                             \
  vtkSetClampMacro(Mass, double, 0.0, 1e9);                                                         \
  vtkGetMacro(Mass, double)

/// Gravity: gravitational acceleration (m/s^2, default (0, 0, -9.81)).
/// Wind: mean wind velocity (m/s, default 0).
/// AirDensity: air density rho (kg/m^3), in [0, 1000] (default 1.2).
/// DragCoefficient: aerodynamic drag coefficient C_d, in [0, 100] (default 1): per triangle
/// f = 1/2 rho C_d A |u_n| u_n n with u the wind relative to the triangle.
/// LiftCoefficient: aerodynamic lift coefficient C_l, in [-100, 100] (default 0).
/// AirDamping: air damping c (1/s), in [0, 1000]: f = -c m v per vertex (default 0).
#define vtkMassSpringClothForcePropertiesMacro()                                                    \
  vtkSetVector3Macro(Gravity, double);                                                              \
  vtkGetVector3Macro(Gravity, double);                                                              \
  vtkSetVector3Macro(Wind, double);                                                                 \
  vtkGetVector3Macro(Wind, double);                                                                 \
  vtkSetClampMacro(AirDensity, double, 0.0, 1000.0);                                                \
  vtkGetMacro(AirDensity, double);                                                                  \
  vtkSetClampMacro(DragCoefficient, double, 0.0, 100.0);                                            \
  vtkGetMacro(DragCoefficient, double);                                                             \
  vtkSetClampMacro(LiftCoefficient, double, -100.0, 100.0);                                         \
  vtkGetMacro(LiftCoefficient, double);                                                             \
  vtkSetClampMacro(AirDamping, double, 0.0, 1000.0);                                                \
  vtkGetMacro(AirDamping, double)

/// The grid, used when there is no input polydata:
/// Resolution: grid vertices along x and y, each in [2, 10000] (default 20 x 20).
/// Size: grid width and height (m), each in [0, 1e6]; must be > 0 (default 1 x 1). NaN is kept
/// (and reported when the scene is built): it compares unequal, so setting it always counts as a
/// change.
/// Origin: grid corner (m, default (0, 0, 0)); the grid spans [Origin, Origin + Size] in x and y
/// at z = Origin[2].
/// Pins: pin preset, 0 none, 1 the two top corners (default), 2 the whole top edge ("top" is the
/// edge y = Origin[1] + Size[1]); SetPinsToNone, SetPinsToTopCorners, SetPinsToTopEdge.
#define vtkMassSpringClothGridPropertiesMacro()                                                     \
  virtual void SetResolution(int nx, int ny)                                                        \
  {                                                                                                 \
    nx = nx < 2 ? 2 : (nx > 10000 ? 10000 : nx);                                                    \
    ny = ny < 2 ? 2 : (ny > 10000 ? 10000 : ny);                                                    \
    if (this->Resolution[0] != nx || this->Resolution[1] != ny)                                     \
    {                                                                                               \
      this->Resolution[0] = nx;                                                                     \
      this->Resolution[1] = ny;                                                                     \
      this->Modified();                                                                             \
    }                                                                                               \
  }                                                                                                 \
  virtual void SetResolution(const int resolution[2])                                               \
  {                                                                                                 \
    this->SetResolution(resolution[0], resolution[1]);                                              \
  }                                                                                                 \
  vtkGetVector2Macro(Resolution, int);                                                              \
  virtual void SetSize(double width, double height)                                                 \
  {                                                                                                 \
    width = width < 0.0 ? 0.0 : (width > 1e6 ? 1e6 : width);                                        \
    height = height < 0.0 ? 0.0 : (height > 1e6 ? 1e6 : height);                                    \
    if (!(this->Size[0] == width) || !(this->Size[1] == height))                                    \
    {                                                                                               \
      this->Size[0] = width;                                                                        \
      this->Size[1] = height;                                                                       \
      this->Modified();                                                                             \
    }                                                                                               \
  }                                                                                                 \
  virtual void SetSize(const double size[2]) { this->SetSize(size[0], size[1]); }                   \
  vtkGetVector2Macro(Size, double);                                                                 \
  vtkSetVector3Macro(Origin, double);                                                               \
  vtkGetVector3Macro(Origin, double);                                                               \
  vtkSetClampMacro(Pins, int, 0, 2);                                                                \
  vtkGetMacro(Pins, int);                                                                           \
  void SetPinsToNone() { this->SetPins(0); }                                                        \
  void SetPinsToTopCorners() { this->SetPins(1); }                                                  \
  void SetPinsToTopEdge() { this->SetPins(2); }

/// The data members of the four property groups above, with their defaults (protected).
#define vtkMassSpringClothSharedMembersMacro()                                                      \
  int Iterations = 10;                                                                              \
  double Tolerance = 1e-10;                                                                         \
  double StructuralStiffness = 1000.0;                                                              \
  double ShearStiffness = 1000.0;                                                                   \
  double BendStiffness = 100.0;                                                                     \
  double StructuralDamping = 0.0;                                                                   \
  double ShearDamping = 0.0;                                                                        \
  double BendDamping = 0.0;                                                                         \
  double RestLengthScale = 1.0;                                                                     \
  double Mass = 1.0;                                                                                \
  double Gravity[3] = { 0.0, 0.0, -9.81 };                                                          \
  double Wind[3] = { 0.0, 0.0, 0.0 };                                                               \
  double AirDensity = 1.2;                                                                          \
  double DragCoefficient = 1.0;                                                                     \
  double LiftCoefficient = 0.0;                                                                     \
  double AirDamping = 0.0;                                                                          \
  int Resolution[2] = { 20, 20 };                                                                   \
  double Size[2] = { 1.0, 1.0 };                                                                    \
  double Origin[3] = { 0.0, 0.0, 0.0 };                                                             \
  int Pins = 1

class vtkAlgorithmOutput;
class vtkTable;

class ANIMKITFILTERS_EXPORT vtkMassSpringClothBase : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMassSpringClothBase, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How ImplicitEuler solves each step (values of ImplicitSolver).
  enum ImplicitSolvers
  {
    BARAFF_WITKIN_CG = 0,
    BARAFF_WITKIN_DIRECT = 1,
    NEWTON = 2
  };
  /// Pin presets of the grid (values of Pins).
  enum PinPresets
  {
    PINS_NONE = 0,
    PINS_TOP_CORNERS = 1,
    PINS_TOP_EDGE = 2
  };

  ///@{
  /// Linear solve of ImplicitEuler: Baraff-Witkin with CG (default), Baraff-Witkin direct, Newton.
  vtkSetClampMacro(ImplicitSolver, int, BARAFF_WITKIN_CG, NEWTON);
  vtkGetMacro(ImplicitSolver, int);
  ///@}

  ///@{
  /// Time step h (s), in [0, 10]; must be > 0 (default 5e-4).
  vtkSetClampMacro(TimeStep, double, 0.0, 10.0);
  vtkGetMacro(TimeStep, double);
  ///@}

  ///@{
  /// Steps per output frame, in [1, 1000000] (default 40).
  vtkSetClampMacro(Substeps, int, 1, 1000000);
  vtkGetMacro(Substeps, int);
  ///@}

  ///@{
  /// Output frames after the initial state, in [1, 100000] (default 100).
  vtkSetClampMacro(NumberOfFrames, int, 1, 100000);
  vtkGetMacro(NumberOfFrames, int);
  ///@}

  /// Iterations per step of Newton and local/global, Tolerance of the implicit solvers (ranges and
  /// defaults: vtkMassSpringClothSolverPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothSolverPropertiesMacro();

  /// Stiffness ks (N/m) and damping kd (N s/m) of the structural, shear and bend springs,
  /// RestLengthScale and total Mass (kg) (ranges and defaults:
  /// vtkMassSpringClothSpringPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothSpringPropertiesMacro();

  /// Gravity (m/s^2), Wind (m/s), AirDensity (kg/m^3), DragCoefficient, LiftCoefficient and
  /// AirDamping (1/s) (ranges and defaults: vtkMassSpringClothForcePropertiesMacro,
  /// vtkMassSpringClothBase.h).
  vtkMassSpringClothForcePropertiesMacro();

  ///@{
  /// Gusts: wind(t) = Wind (1 + GustAmplitude sin(2 pi GustFrequency t)); amplitude in [0, 10]
  /// (relative), frequency in [0, 1000] Hz (defaults 0).
  vtkSetClampMacro(GustAmplitude, double, 0.0, 10.0);
  vtkGetMacro(GustAmplitude, double);
  vtkSetClampMacro(GustFrequency, double, 0.0, 1000.0);
  vtkGetMacro(GustFrequency, double);
  ///@}

  ///@{
  /// Collision thickness (m), in [0, 10]: vertices are kept this far from obstacles (default 0.01).
  vtkSetClampMacro(Thickness, double, 0.0, 10.0);
  vtkGetMacro(Thickness, double);
  ///@}

  ///@{
  /// Coulomb friction coefficient of all obstacles, in [0, 100] (default 0.2).
  vtkSetClampMacro(Friction, double, 0.0, 100.0);
  vtkGetMacro(Friction, double);
  ///@}

  ///@{
  /// Ground plane obstacle through GroundOrigin (m) with normal GroundNormal (default off,
  /// (0, 0, -1), (0, 0, 1)).
  vtkSetMacro(GroundPlane, vtkTypeBool);
  vtkGetMacro(GroundPlane, vtkTypeBool);
  vtkBooleanMacro(GroundPlane, vtkTypeBool);
  vtkSetVector3Macro(GroundOrigin, double);
  vtkGetVector3Macro(GroundOrigin, double);
  vtkSetVector3Macro(GroundNormal, double);
  vtkGetVector3Macro(GroundNormal, double);
  ///@}

  ///@{
  /// Sphere obstacle of SphereCenter (m) and SphereRadius (m, in [0, 1e6]; > 0 when on)
  /// (default off, (0.5, 0.5, -0.5), 0.25).
  vtkSetMacro(Sphere, vtkTypeBool);
  vtkGetMacro(Sphere, vtkTypeBool);
  vtkBooleanMacro(Sphere, vtkTypeBool);
  vtkSetVector3Macro(SphereCenter, double);
  vtkGetVector3Macro(SphereCenter, double);
  vtkSetClampMacro(SphereRadius, double, 0.0, 1e6);
  vtkGetMacro(SphereRadius, double);
  ///@}

  /// The grid used without input: Resolution, Size (m), Origin (m) and Pins (ranges and defaults:
  /// vtkMassSpringClothGridPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothGridPropertiesMacro();

  ///@{
  /// Obstacles on input port 1 (triangle meshes; repeatable, optional).
  void AddObstacleConnection(vtkAlgorithmOutput* output);
  void RemoveAllObstacles();
  ///@}

  /// Simulation steps taken since the cache was last discarded (replays included), summed over
  /// the integrators: a request for one more frame adds Substeps per integrator.
  long long GetNumberOfStepsTaken();
  /// Frames in the cache, the smallest over the integrators (the initial state counts as one;
  /// 0 when there is no cache).
  int GetNumberOfCachedFrames();
  /// Status of the cached run: "ok", "diverged at step k (t = ...): cause", or "" without cache;
  /// vtkMassSpringClothComparison joins "Name: status" of each integrator with "; ".
  const char* GetStatus();

protected:
  vtkMassSpringClothBase();
  ~vtkMassSpringClothBase() override;

  /// Port 0: optional cloth polydata; port 1: optional, repeatable obstacle polydata.
  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// Advertises the frame times on both output ports.
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  /// Requests the whole inputs, without a time.
  int RequestUpdateExtent(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  /// One request, for the time the consumer asked for (frame k, see the class description): on
  /// piece 0 only, builds or keeps the scene (UpdateScene with SelectIntegrators), AdvanceTo(k),
  /// FillOutputs(k), and stamps both outputs with t_k (DATA_TIME_STEP). An exception of the steps
  /// ("simulation failed: ...", the scene is dropped) or of the output ("output failed: ...") is
  /// reported with vtkErrorMacro and gives empty output; an abort gives no new output.
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  /// The integrators to run (animkit::cloth::IntegratorType values), in output order; false after
  /// reporting an error with vtkErrorMacro.
  virtual bool SelectIntegrators(std::vector<int>& integrators) = 0;
  /// Called after UpdateScene built a new scene (default: nothing).
  virtual void SceneChanged() {}
  /// Advances every cache of Scene up to frame k with progress reports and abort checks, and sets
  /// Scene->Status; returns false when aborted. May throw.
  virtual bool AdvanceTo(int k) = 0;
  /// Fills output port 0 (`output`) and port 1 (`table`) with frame k, or with the last valid
  /// frame before k of a run that diverged. May throw.
  virtual void FillOutputs(int k, vtkDataObject* output, vtkTable* table) = 0;

  /// Makes the scene of the inputs and the properties and one frame cache per entry of
  /// `integrators` (animkit::cloth::IntegratorType values), unless the kept ones were built from
  /// equal settings, integrators and input data. Returns 0 after reporting an error with
  /// vtkErrorMacro (the scene is then dropped), 1 when the kept scene and caches serve, 2 when they
  /// were built anew. The scene, caches and current settings are in Scene
  /// (private/vtkMassSpringClothScene.h).
  int UpdateScene(vtkInformationVector** inputVector, const std::vector<int>& integrators);

  vtkMassSpringClothSharedMembersMacro();
  int ImplicitSolver;
  double TimeStep;
  int Substeps;
  int NumberOfFrames;
  double GustAmplitude;
  double GustFrequency;
  double Thickness;
  double Friction;
  vtkTypeBool GroundPlane;
  double GroundOrigin[3];
  double GroundNormal[3];
  vtkTypeBool Sphere;
  double SphereCenter[3];
  double SphereRadius;

  /// The scene, its frame caches and what they were built from (private/vtkMassSpringClothScene.h).
  struct vtkScene;
  vtkScene* Scene;

private:
  vtkMassSpringClothBase(const vtkMassSpringClothBase&) = delete;
  void operator=(const vtkMassSpringClothBase&) = delete;
};

#ifndef __VTK_WRAP__
/// Prints the properties of the shared groups (solver, springs, forces, grid) of `self`, a
/// vtkMassSpringClothBase or a vtkMassSpringAnalysis, one "Name: value" line each (PrintSelf).
template <class T>
void vtkMassSpringClothPrintSharedProperties(T* self, ostream& os, vtkIndent indent)
{
  auto vec3 = [&os](const double* v) { os << v[0] << " " << v[1] << " " << v[2] << "\n"; };
  os << indent << "Iterations: " << self->GetIterations() << "\n";
  os << indent << "Tolerance: " << self->GetTolerance() << "\n";
  os << indent << "StructuralStiffness: " << self->GetStructuralStiffness() << "\n";
  os << indent << "ShearStiffness: " << self->GetShearStiffness() << "\n";
  os << indent << "BendStiffness: " << self->GetBendStiffness() << "\n";
  os << indent << "StructuralDamping: " << self->GetStructuralDamping() << "\n";
  os << indent << "ShearDamping: " << self->GetShearDamping() << "\n";
  os << indent << "BendDamping: " << self->GetBendDamping() << "\n";
  os << indent << "RestLengthScale: " << self->GetRestLengthScale() << "\n";
  os << indent << "Mass: " << self->GetMass() << "\n";
  os << indent << "Gravity: ";
  vec3(self->GetGravity());
  os << indent << "Wind: ";
  vec3(self->GetWind());
  os << indent << "AirDensity: " << self->GetAirDensity() << "\n";
  os << indent << "DragCoefficient: " << self->GetDragCoefficient() << "\n";
  os << indent << "LiftCoefficient: " << self->GetLiftCoefficient() << "\n";
  os << indent << "AirDamping: " << self->GetAirDamping() << "\n";
  os << indent << "Resolution: " << self->GetResolution()[0] << " " << self->GetResolution()[1]
     << "\n";
  os << indent << "Size: " << self->GetSize()[0] << " " << self->GetSize()[1] << "\n";
  os << indent << "Origin: ";
  vec3(self->GetOrigin());
  os << indent << "Pins: " << self->GetPins() << "\n";
}
#endif

#endif
