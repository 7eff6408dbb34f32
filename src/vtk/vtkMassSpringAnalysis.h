/**
 * @class vtkMassSpringAnalysis
 * @brief Numerical analysis of a mass-spring scene for stability and convergence studies:
 * the linearized stiffness and damping matrices, many short runs that report only how they
 * ended, and the per-iteration iterates of one implicit Euler step.
 *
 * Not a pipeline filter: a scene plus methods, for scripted studies (animkit.study) that run
 * hundreds of short cases. The scene is the one vtkMassSpringCloth builds from the same settings
 * (same property names, ranges, defaults and units): a regular grid of Resolution vertices
 * spanning Size (m) from Origin with the Pins preset when no input is set, or the polydata given
 * to SetInputData: its triangles become cloth (one structural spring per edge, one bend spring
 * across each interior edge, area-weighted masses) or its lines become structural springs, with
 * the optional point arrays `Mass` (kg), `Velocity` (m/s) and `Pinned` (non-zero = fixed).
 * No obstacles. The scene is rebuilt when a property or the input changes.
 *
 * Methods (each returns 1 on success, 0 after reporting an error with vtkErrorMacro):
 * - GetSprings / GetMasses / GetPinnedVertices / GetRestPositions: the model, for independent
 *   assemblies (e.g. with SciPy) and plots.
 * - Linearize: triplets of K = -df/dx and C = -df/dv (3#V by 3#V, unknown 3 i + d) at a state
 *   (animkit::cloth::linearize); omega_max^2 = lambda_max(M^-1 K) on the free unknowns.
 * - RunCase: runs an integrator for a number of steps with the Simulator's energy ledger and
 *   divergence detection (animkit::cloth::run_case) and keeps the outcome (GetCase*).
 * - ComputeStepIterates: positions after k = 0..K iterations of one implicit Euler step by
 *   local/global, Newton or conjugate gradients, with their run times
 *   (animkit::cloth::implicit_step_iterates; Liu et al. 2013, Fig. 2).
 */
#ifndef vtkMassSpringAnalysis_h
#define vtkMassSpringAnalysis_h

#include "AnimKitFiltersModule.h"
#include "vtkMassSpringClothBase.h" // for the property macros shared with the cloth filters
#include "vtkObject.h"

class vtkDataArray;
class vtkDoubleArray;
class vtkIntArray;
class vtkPolyData;

class ANIMKITFILTERS_EXPORT vtkMassSpringAnalysis : public vtkObject
{
public:
  static vtkMassSpringAnalysis* New();
  vtkTypeMacro(vtkMassSpringAnalysis, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Integrators (the values of vtkMassSpringCloth::Integrator).
  vtkMassSpringClothIntegratorTypesMacro();
  /// Solvers of one implicit step for ComputeStepIterates.
  enum StepSolvers
  {
    STEP_LOCAL_GLOBAL = 0,
    STEP_NEWTON = 1,
    STEP_CONJUGATE_GRADIENTS = 2
  };

  ///@{
  /// Cloth (triangles) or springs (lines) with optional point arrays Mass, Velocity, Pinned;
  /// nullptr (default) selects the grid. The polydata is kept by reference.
  void SetInputData(vtkPolyData* input);
  vtkPolyData* GetInputData();
  ///@}

  ///@{
  /// Initial velocities (#V by 3, m/s) added to the scene's (e.g. a small seeded perturbation
  /// that excites every mode); nullptr (default) adds nothing. Kept by reference.
  void SetVelocityPerturbation(vtkDataArray* velocities);
  ///@}

  ///@{
  /// Linear solve of ImplicitEuler in RunCase: 0 Baraff-Witkin CG (default), 1 Baraff-Witkin
  /// direct, 2 Newton.
  vtkSetClampMacro(ImplicitSolver, int, 0, 2);
  vtkGetMacro(ImplicitSolver, int);
  ///@}

  /// Iterations per step of Newton and local/global, Tolerance of the implicit solvers (ranges and
  /// defaults: vtkMassSpringClothSolverPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothSolverPropertiesMacro();

  ///@{
  /// Cap on conjugate-gradient iterations per step, in [1, 1000000] (default 1000).
  vtkSetClampMacro(CGMaxIterations, int, 1, 1000000);
  vtkGetMacro(CGMaxIterations, int);
  ///@}

  ///@{
  /// Divergence limits of RunCase (animkit::cloth::DivergenceLimits): the run stops when the
  /// ledger total rises by more than EnergyGrowthLimit times the energy scale, falls by more than
  /// EnergyLossLimit times the energy scale (both in [1e-6, 1e300], default 1e3), or a spring
  /// strain exceeds StrainLimit (in [1e-6, 1e300], default 10).
  vtkSetClampMacro(EnergyGrowthLimit, double, 1e-6, 1e300);
  vtkGetMacro(EnergyGrowthLimit, double);
  vtkSetClampMacro(EnergyLossLimit, double, 1e-6, 1e300);
  vtkGetMacro(EnergyLossLimit, double);
  vtkSetClampMacro(StrainLimit, double, 1e-6, 1e300);
  vtkGetMacro(StrainLimit, double);
  ///@}

  /// Stiffness ks (N/m) and damping kd (N s/m) of the structural, shear and bend springs,
  /// RestLengthScale and total Mass (kg) (ranges and defaults:
  /// vtkMassSpringClothSpringPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothSpringPropertiesMacro();

  /// Gravity (m/s^2), Wind (m/s), AirDensity (kg/m^3), DragCoefficient, LiftCoefficient and
  /// AirDamping (1/s) (ranges and defaults: vtkMassSpringClothForcePropertiesMacro,
  /// vtkMassSpringClothBase.h).
  vtkMassSpringClothForcePropertiesMacro();

  /// The grid used without input: Resolution, Size (m), Origin (m) and Pins (ranges and defaults:
  /// vtkMassSpringClothGridPropertiesMacro, vtkMassSpringClothBase.h).
  vtkMassSpringClothGridPropertiesMacro();

  ///@{
  /// Threads of the core's OpenMP loops started from the calling thread (omp_set_num_threads;
  /// at least 1). Results do not depend on it; studies that run many cases in parallel
  /// processes use 1 per process.
  static void SetNumberOfThreads(int threads);
  static int GetNumberOfThreads();
  ///@}

  /// Number of vertices of the scene, or -1 (after an error message) if it cannot be built.
  int GetNumberOfVertices();

  /// The springs: `ends` (#S by 2 vertex indices), `restLength` (m), `stiffness` ks (N/m),
  /// `damping` kd (N s/m), `type` (0 structural, 1 shear, 2 bend). Any argument may be nullptr.
  int GetSprings(vtkIntArray* ends, vtkDoubleArray* restLength, vtkDoubleArray* stiffness,
    vtkDoubleArray* damping, vtkIntArray* type);
  /// Per-vertex masses (#V, kg).
  int GetMasses(vtkDoubleArray* masses);
  /// Indices of the pinned vertices (sorted).
  int GetPinnedVertices(vtkIntArray* pinned);
  /// Initial positions x0 (#V by 3, m) and velocities v0 (#V by 3, m/s, perturbation included);
  /// either may be nullptr.
  int GetInitialState(vtkDoubleArray* positions, vtkDoubleArray* velocities);

  /// Triplets (row, column, value) of K = -df/dx (N/m) into `stiffness` and of C = -df/dv
  /// (N s/m) into `damping` (3 components per tuple; either may be nullptr), at positions `x`
  /// (#V by 3; nullptr = the initial positions) and velocities `v` (nullptr = 0) at time 0.
  int Linearize(vtkDataArray* x, vtkDataArray* v, vtkDoubleArray* stiffness, vtkDoubleArray* damping);

  /// Runs `steps` steps of size h (s) of `integrator` (IntegratorTypes) from the initial state
  /// and keeps the outcome for the GetCase* methods.
  int RunCase(int integrator, double h, vtkIdType steps);
  ///@{
  /// Outcome of the last RunCase: whether it diverged, at which step and time (s), the cause,
  /// the status message ("ok" or "diverged at step k (t = ...): cause", as the filters' Status),
  /// the valid steps taken, the largest and the final relative energy drift, the largest rise and
  /// the largest fall of the ledger total in units of the energy scale, the largest strain,
  /// the solver iterations summed over the steps, the wall-clock time (s) and the final state.
  bool GetCaseDiverged();
  vtkIdType GetCaseDivergenceStep();
  double GetCaseDivergenceTime();
  const char* GetCaseCause();
  const char* GetCaseStatus();
  vtkIdType GetCaseStepsTaken();
  double GetCaseMaxRelativeDrift();
  double GetCaseFinalRelativeDrift();
  double GetCaseMaxEnergyRise();
  double GetCaseMaxEnergyFall();
  double GetCaseMaxStrain();
  vtkIdType GetCaseIterations();
  double GetCaseSeconds();
  double GetCaseFinalTime();
  int GetCaseFinalState(vtkDoubleArray* positions, vtkDoubleArray* velocities);
  ///@}

  /// Iterates of one implicit Euler step of size h (s) from the state (x, v, t) (nullptr = the
  /// initial positions / velocities) by `solver` (StepSolvers): `positions` gets
  /// iterations + 1 tuples of 3#V components (vertex i, component d at 3 i + d), `seconds` the
  /// run time of the step with k iterations (s), `objectives` the local/global objective after
  /// k iterations (empty for the other solvers); any output may be nullptr.
  int ComputeStepIterates(int solver, double h, int iterations, vtkDataArray* x, vtkDataArray* v,
    double t, vtkDoubleArray* positions, vtkDoubleArray* seconds, vtkDoubleArray* objectives);
  /// Local/global prefactorization time (s) of the last ComputeStepIterates (0 otherwise).
  double GetFactorizationSeconds();

protected:
  vtkMassSpringAnalysis();
  ~vtkMassSpringAnalysis() override;

  vtkMassSpringClothSharedMembersMacro();
  int ImplicitSolver;
  int CGMaxIterations;
  double EnergyGrowthLimit;
  double EnergyLossLimit;
  double StrainLimit;

private:
  vtkMassSpringAnalysis(const vtkMassSpringAnalysis&) = delete;
  void operator=(const vtkMassSpringAnalysis&) = delete;

  // Builds the model and the force field when a setting or the input changed since the last
  // build; throws animkit::Error naming the offending property or input.
  void Prepare();

  struct vtkInternals;
  vtkInternals* Internals;
};

#endif
