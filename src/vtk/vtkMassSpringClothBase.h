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
 *
 * The scene and one frame cache per integrator are kept between requests and rebuilt only when a
 * setting that changes the simulated frames (compared by value, so toggling the abort flags keeps
 * them; NumberOfFrames only limits the run and keeps them too), the integrators, or the MTime of
 * an input data object changed (UpdateScene).
 */
#ifndef vtkMassSpringClothBase_h
#define vtkMassSpringClothBase_h

#include "AnimKitFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <vector> // for the integrators of UpdateScene

class vtkAlgorithmOutput;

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

  ///@{
  /// Newton and local/global iterations per step, in [1, 10000] (default 10).
  vtkSetClampMacro(Iterations, int, 1, 10000);
  vtkGetMacro(Iterations, int);
  ///@}

  ///@{
  /// Relative tolerance of the implicit solvers, in [0, 1] (default 1e-10).
  vtkSetClampMacro(Tolerance, double, 0.0, 1.0);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// Spring stiffness ks (N/m), in [0, 1e9] (defaults 1000, 1000, 100).
  vtkSetClampMacro(StructuralStiffness, double, 0.0, 1e9);
  vtkGetMacro(StructuralStiffness, double);
  vtkSetClampMacro(ShearStiffness, double, 0.0, 1e9);
  vtkGetMacro(ShearStiffness, double);
  vtkSetClampMacro(BendStiffness, double, 0.0, 1e9);
  vtkGetMacro(BendStiffness, double);
  ///@}

  ///@{
  /// Spring damping kd (N s/m), in [0, 1e6] (defaults 0).
  vtkSetClampMacro(StructuralDamping, double, 0.0, 1e6);
  vtkGetMacro(StructuralDamping, double);
  vtkSetClampMacro(ShearDamping, double, 0.0, 1e6);
  vtkGetMacro(ShearDamping, double);
  vtkSetClampMacro(BendDamping, double, 0.0, 1e6);
  vtkGetMacro(BendDamping, double);
  ///@}

  ///@{
  /// Rest length = initial length * RestLengthScale, in [0.01, 100] (< 1 pre-tensions; default 1).
  vtkSetClampMacro(RestLengthScale, double, 0.01, 100.0);
  vtkGetMacro(RestLengthScale, double);
  ///@}

  ///@{
  /// Total mass (kg) when the input has no Mass array, in [0, 1e9]; must be > 0 (default 1).
  vtkSetClampMacro(Mass, double, 0.0, 1e9);
  vtkGetMacro(Mass, double);
  ///@}

  ///@{
  /// Gravitational acceleration (m/s^2, default (0, 0, -9.81)).
  vtkSetVector3Macro(Gravity, double);
  vtkGetVector3Macro(Gravity, double);
  ///@}

  ///@{
  /// Mean wind velocity (m/s, default 0).
  vtkSetVector3Macro(Wind, double);
  vtkGetVector3Macro(Wind, double);
  ///@}

  ///@{
  /// Air density rho (kg/m^3), in [0, 1000] (default 1.2).
  vtkSetClampMacro(AirDensity, double, 0.0, 1000.0);
  vtkGetMacro(AirDensity, double);
  ///@}

  ///@{
  /// Aerodynamic drag coefficient C_d, in [0, 100] (default 1): per triangle
  /// f = 1/2 rho C_d A |u_n| u_n n with u the wind relative to the triangle.
  vtkSetClampMacro(DragCoefficient, double, 0.0, 100.0);
  vtkGetMacro(DragCoefficient, double);
  ///@}

  ///@{
  /// Aerodynamic lift coefficient C_l, in [-100, 100] (default 0).
  vtkSetClampMacro(LiftCoefficient, double, -100.0, 100.0);
  vtkGetMacro(LiftCoefficient, double);
  ///@}

  ///@{
  /// Gusts: wind(t) = Wind (1 + GustAmplitude sin(2 pi GustFrequency t)); amplitude in [0, 10]
  /// (relative), frequency in [0, 1000] Hz (defaults 0).
  vtkSetClampMacro(GustAmplitude, double, 0.0, 10.0);
  vtkGetMacro(GustAmplitude, double);
  vtkSetClampMacro(GustFrequency, double, 0.0, 1000.0);
  vtkGetMacro(GustFrequency, double);
  ///@}

  ///@{
  /// Air damping c (1/s), in [0, 1000]: f = -c m v per vertex (default 0).
  vtkSetClampMacro(AirDamping, double, 0.0, 1000.0);
  vtkGetMacro(AirDamping, double);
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

  ///@{
  /// Grid vertices along x and y, each in [2, 10000] (default 20 x 20; source mode only).
  virtual void SetResolution(int nx, int ny);
  virtual void SetResolution(const int resolution[2]) { this->SetResolution(resolution[0], resolution[1]); }
  vtkGetVector2Macro(Resolution, int);
  ///@}

  ///@{
  /// Grid width and height (m), each in [0, 1e6]; must be > 0 (default 1 x 1; source mode only).
  virtual void SetSize(double width, double height);
  virtual void SetSize(const double size[2]) { this->SetSize(size[0], size[1]); }
  vtkGetVector2Macro(Size, double);
  ///@}

  ///@{
  /// Grid corner (m, default (0, 0, 0); source mode only).
  vtkSetVector3Macro(Origin, double);
  vtkGetVector3Macro(Origin, double);
  ///@}

  ///@{
  /// Pin preset of the grid: none, the two top corners (default), the whole top edge.
  vtkSetClampMacro(Pins, int, PINS_NONE, PINS_TOP_EDGE);
  vtkGetMacro(Pins, int);
  void SetPinsToNone() { this->SetPins(PINS_NONE); }
  void SetPinsToTopCorners() { this->SetPins(PINS_TOP_CORNERS); }
  void SetPinsToTopEdge() { this->SetPins(PINS_TOP_EDGE); }
  ///@}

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

  /// Makes the scene of the inputs and the properties and one frame cache per entry of
  /// `integrators` (animkit::cloth::IntegratorType values), unless the kept ones were built from
  /// equal settings, integrators and input data. Returns 0 after reporting an error with
  /// vtkErrorMacro (the scene is then dropped), 1 when the kept scene and caches serve, 2 when they
  /// were built anew. The scene, caches and current settings are in Scene
  /// (private/vtkMassSpringClothScene.h).
  int UpdateScene(vtkInformationVector** inputVector, const std::vector<int>& integrators);

  int ImplicitSolver;
  double TimeStep;
  int Substeps;
  int NumberOfFrames;
  int Iterations;
  double Tolerance;
  double StructuralStiffness;
  double ShearStiffness;
  double BendStiffness;
  double StructuralDamping;
  double ShearDamping;
  double BendDamping;
  double RestLengthScale;
  double Mass;
  double Gravity[3];
  double Wind[3];
  double AirDensity;
  double DragCoefficient;
  double LiftCoefficient;
  double GustAmplitude;
  double GustFrequency;
  double AirDamping;
  double Thickness;
  double Friction;
  vtkTypeBool GroundPlane;
  double GroundOrigin[3];
  double GroundNormal[3];
  vtkTypeBool Sphere;
  double SphereCenter[3];
  double SphereRadius;
  int Resolution[2];
  double Size[2];
  double Origin[3];
  int Pins;

  /// The scene, its frame caches and what they were built from (private/vtkMassSpringClothScene.h).
  struct vtkScene;
  vtkScene* Scene;

private:
  vtkMassSpringClothBase(const vtkMassSpringClothBase&) = delete;
  void operator=(const vtkMassSpringClothBase&) = delete;
};

#endif
