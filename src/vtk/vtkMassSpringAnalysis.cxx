#include "vtkMassSpringAnalysis.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cloth/analysis.h"
#include "cloth/builders.h"
#include "common/error.h"

namespace cloth = animkit::cloth;
using animkit::Points;
using animkit::require;

namespace
{

void RequireFinite(double value, const char* name)
{
  require(std::isfinite(value), name, " is not a finite number (got ", value, ")");
}

void RequireFinite(const double value[3], const char* name)
{
  require(std::isfinite(value[0]) && std::isfinite(value[1]) && std::isfinite(value[2]), name,
    " (", value[0], ", ", value[1], ", ", value[2], ") has a component that is not a finite number");
}

// #tuples by `components` array -> Eigen (rows = tuples), checked against the expected size.
Eigen::MatrixXd ReadArray(vtkDataArray* a, vtkIdType rows, int components, const char* what)
{
  require(a->GetNumberOfComponents() == components, what, " has ", a->GetNumberOfComponents(),
    " components, expected ", components);
  require(a->GetNumberOfTuples() == rows, what, " has ", a->GetNumberOfTuples(),
    " tuples, expected ", rows);
  Eigen::MatrixXd m(rows, components);
  for (vtkIdType i = 0; i < rows; ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      const double value = a->GetComponent(i, c);
      require(std::isfinite(value), what, " has a non-finite value at tuple ", i, " component ", c);
      m(i, c) = value;
    }
  }
  return m;
}

Points ReadState(vtkDataArray* a, int nv, const char* what)
{
  return ReadArray(a, nv, 3, what);
}

void WriteTriplets(const Eigen::SparseMatrix<double>& m, vtkDoubleArray* out)
{
  out->SetNumberOfComponents(3);
  out->SetNumberOfTuples(m.nonZeros());
  vtkIdType k = 0;
  for (Eigen::Index c = 0; c < m.outerSize(); ++c)
  {
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, c); it; ++it, ++k)
    {
      out->SetTypedComponent(k, 0, static_cast<double>(it.row()));
      out->SetTypedComponent(k, 1, static_cast<double>(it.col()));
      out->SetTypedComponent(k, 2, it.value());
    }
  }
}

void WritePoints(const Points& p, vtkDoubleArray* out)
{
  out->SetNumberOfComponents(3);
  out->SetNumberOfTuples(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < 3; ++d)
      out->SetTypedComponent(i, d, p(i, d));
}

} // namespace

struct vtkMassSpringAnalysis::vtkInternals
{
  vtkSmartPointer<vtkPolyData> Input;
  vtkSmartPointer<vtkDataArray> Perturbation;
  std::unique_ptr<cloth::Model> Model;
  cloth::ForceField Field;
  vtkMTimeType BuiltAt = 0;
  vtkMTimeType InputTime = 0;
  vtkMTimeType PerturbationTime = 0;
  cloth::CaseOutcome Case;
  std::string CaseStatus;
  double FactorizationSeconds = 0.0;
};

vtkStandardNewMacro(vtkMassSpringAnalysis);

vtkMassSpringAnalysis::vtkMassSpringAnalysis()
  : ImplicitSolver(0)
  , CGMaxIterations(1000)
  , EnergyGrowthLimit(1e3)
  , EnergyLossLimit(1e3)
  , StrainLimit(10.0)
  , Internals(new vtkInternals)
{
  this->Internals->CaseStatus = "";
}

vtkMassSpringAnalysis::~vtkMassSpringAnalysis()
{
  delete this->Internals;
}

void vtkMassSpringAnalysis::SetInputData(vtkPolyData* input)
{
  if (this->Internals->Input != input)
  {
    this->Internals->Input = input;
    this->Modified();
  }
}

vtkPolyData* vtkMassSpringAnalysis::GetInputData()
{
  return this->Internals->Input;
}

void vtkMassSpringAnalysis::SetVelocityPerturbation(vtkDataArray* velocities)
{
  if (this->Internals->Perturbation != velocities)
  {
    this->Internals->Perturbation = velocities;
    this->Modified();
  }
}

namespace
{

// Builds the model of the analysis' settings (grid or input polydata).
cloth::Model BuildModel(vtkPolyData* input, const cloth::SpringSet& springs, double mass,
  const int resolution[2], const double size[2], const double origin[3], int pins)
{
  if (input == nullptr)
  {
    RequireFinite(size[0], "Size[0]");
    RequireFinite(size[1], "Size[1]");
    RequireFinite(origin, "Origin");
    cloth::GridSpec spec;
    spec.nx = resolution[0];
    spec.ny = resolution[1];
    spec.width = size[0];
    spec.height = size[1];
    spec.total_mass = mass;
    spec.springs = springs;
    spec.pins = static_cast<cloth::GridPins>(pins);
    cloth::Model model = cloth::make_grid(spec);
    model.x0.rowwise() += Eigen::RowVector3d(origin[0], origin[1], origin[2]);
    return model;
  }

  const vtkIdType n = input->GetNumberOfPoints();
  require(n > 0 && input->GetPoints() != nullptr, "the input has no points");
  require(input->GetNumberOfVerts() == 0 && input->GetNumberOfStrips() == 0, "the input has ",
    input->GetNumberOfVerts(), " vertex cells and ", input->GetNumberOfStrips(),
    " triangle strips; only triangles (cloth) and lines (springs) are accepted");
  const vtkIdType nlines = input->GetNumberOfLines(), npolys = input->GetNumberOfPolys();
  require(nlines + npolys > 0, "the input has no cells (expected triangles or lines)");
  require(nlines == 0 || npolys == 0, "the input mixes ", npolys, " polygons and ", nlines,
    " lines; give either triangles (cloth) or lines (springs)");
  Points x(n, 3);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    input->GetPoints()->GetPoint(i, p);
    RequireFinite(p, "input point");
    x.row(i) << p[0], p[1], p[2];
  }
  vtkPointData* pd = input->GetPointData();
  Eigen::VectorXd masses;
  if (vtkDataArray* a = pd->GetArray("Mass"))
  {
    masses = ReadArray(a, n, 1, "input point array 'Mass'").col(0);
    for (vtkIdType i = 0; i < n; ++i)
      require(masses[i] > 0.0, "input point array 'Mass' has a zero or negative mass at point ", i,
        " (", masses[i], " kg)");
  }

  cloth::Model model;
  if (npolys > 0)
  {
    animkit::Triangles f(npolys, 3);
    auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
    vtkIdType t = 0;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++t)
    {
      vtkIdType npts;
      const vtkIdType* ids;
      it->GetCurrentCell(npts, ids);
      require(npts == 3, "input cell ", nlines + t, " is a polygon with ", npts,
        " points; only triangles and lines are accepted");
      f.row(t) << static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2]);
    }
    model = cloth::make_from_mesh(x, f, springs, mass, masses);
  }
  else
  {
    std::vector<std::pair<int, int>> segments;
    auto it = vtk::TakeSmartPointer(input->GetLines()->NewIterator());
    vtkIdType c = 0;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++c)
    {
      vtkIdType npts;
      const vtkIdType* ids;
      it->GetCurrentCell(npts, ids);
      require(npts >= 2, "input cell ", c, " is a line with ", npts, " point(s)");
      for (vtkIdType k = 0; k + 1 < npts; ++k)
        segments.emplace_back(static_cast<int>(ids[k]), static_cast<int>(ids[k + 1]));
    }
    Eigen::Matrix<int, Eigen::Dynamic, 2> e(static_cast<Eigen::Index>(segments.size()), 2);
    for (Eigen::Index k = 0; k < e.rows(); ++k)
    {
      e(k, 0) = segments[static_cast<std::size_t>(k)].first;
      e(k, 1) = segments[static_cast<std::size_t>(k)].second;
    }
    model = cloth::make_line_network(
      x, e, springs.structural, springs.rest_length_scale, mass, masses);
  }
  if (vtkDataArray* a = pd->GetArray("Velocity"))
    model.v0 = ReadState(a, static_cast<int>(n), "input point array 'Velocity'");
  if (vtkDataArray* a = pd->GetArray("Pinned"))
  {
    const Eigen::MatrixXd flags = ReadArray(a, n, 1, "input point array 'Pinned'");
    model.pinned.clear();
    for (vtkIdType i = 0; i < n; ++i)
      if (flags(i, 0) != 0.0)
        model.pinned.push_back(static_cast<int>(i));
  }
  model.validate();
  return model;
}

} // namespace

void vtkMassSpringAnalysis::Prepare()
{
  vtkInternals& in = *this->Internals;
  const vtkMTimeType inputTime = in.Input ? in.Input->GetMTime() : 0;
  const vtkMTimeType perturbationTime = in.Perturbation ? in.Perturbation->GetMTime() : 0;
  if (in.Model && in.BuiltAt >= this->GetMTime() && in.InputTime == inputTime &&
    in.PerturbationTime == perturbationTime)
  {
    return;
  }
  in.Model.reset();

  RequireFinite(this->Tolerance, "Tolerance");
  RequireFinite(this->StructuralStiffness, "StructuralStiffness");
  RequireFinite(this->ShearStiffness, "ShearStiffness");
  RequireFinite(this->BendStiffness, "BendStiffness");
  RequireFinite(this->StructuralDamping, "StructuralDamping");
  RequireFinite(this->ShearDamping, "ShearDamping");
  RequireFinite(this->BendDamping, "BendDamping");
  RequireFinite(this->RestLengthScale, "RestLengthScale");
  RequireFinite(this->Mass, "Mass");
  require(this->Mass > 0.0, "Mass must be > 0 kg (got ", this->Mass,
    "; negative values are clamped to 0)");
  RequireFinite(this->Gravity, "Gravity");
  RequireFinite(this->Wind, "Wind");
  RequireFinite(this->AirDensity, "AirDensity");
  RequireFinite(this->DragCoefficient, "DragCoefficient");
  RequireFinite(this->LiftCoefficient, "LiftCoefficient");
  RequireFinite(this->AirDamping, "AirDamping");
  RequireFinite(this->EnergyGrowthLimit, "EnergyGrowthLimit");
  RequireFinite(this->EnergyLossLimit, "EnergyLossLimit");
  RequireFinite(this->StrainLimit, "StrainLimit");

  cloth::SpringSet springs;
  springs.structural = { this->StructuralStiffness, this->StructuralDamping };
  springs.shear = { this->ShearStiffness, this->ShearDamping };
  springs.bend = { this->BendStiffness, this->BendDamping };
  springs.rest_length_scale = this->RestLengthScale;
  auto model = std::make_unique<cloth::Model>(BuildModel(in.Input, springs, this->Mass,
    this->Resolution, this->Size, this->Origin, this->Pins));
  if (in.Perturbation)
  {
    model->v0 += ReadState(in.Perturbation, model->num_vertices(), "VelocityPerturbation");
  }

  cloth::ForceField field;
  field.gravity = animkit::Vec3(this->Gravity[0], this->Gravity[1], this->Gravity[2]);
  field.wind = animkit::Vec3(this->Wind[0], this->Wind[1], this->Wind[2]);
  field.air_density = this->AirDensity;
  field.drag_coefficient = this->DragCoefficient;
  field.lift_coefficient = this->LiftCoefficient;
  field.air_damping = this->AirDamping;
  cloth::System check(*model, field); // validates the model with the field

  in.Model = std::move(model);
  in.Field = field;
  in.BuiltAt = this->GetMTime();
  in.InputTime = inputTime;
  in.PerturbationTime = perturbationTime;
}

void vtkMassSpringAnalysis::SetNumberOfThreads(int threads)
{
  omp_set_num_threads(std::max(1, threads));
}

int vtkMassSpringAnalysis::GetNumberOfThreads()
{
  return omp_get_max_threads();
}

int vtkMassSpringAnalysis::GetNumberOfVertices()
{
  try
  {
    this->Prepare();
    return this->Internals->Model->num_vertices();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return -1;
  }
}

int vtkMassSpringAnalysis::GetSprings(vtkIntArray* ends, vtkDoubleArray* restLength,
  vtkDoubleArray* stiffness, vtkDoubleArray* damping, vtkIntArray* type)
{
  try
  {
    this->Prepare();
    const cloth::Springs& s = this->Internals->Model->springs;
    const auto n = static_cast<vtkIdType>(s.size());
    if (ends)
    {
      ends->SetNumberOfComponents(2);
      ends->SetNumberOfTuples(n);
    }
    for (vtkDoubleArray* a : { restLength, stiffness, damping })
    {
      if (a)
      {
        a->SetNumberOfComponents(1);
        a->SetNumberOfTuples(n);
      }
    }
    if (type)
    {
      type->SetNumberOfComponents(1);
      type->SetNumberOfTuples(n);
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      const auto i = static_cast<std::size_t>(k);
      if (ends)
      {
        ends->SetTypedComponent(k, 0, s.a[i]);
        ends->SetTypedComponent(k, 1, s.b[i]);
      }
      if (restLength)
        restLength->SetValue(k, s.rest_length[i]);
      if (stiffness)
        stiffness->SetValue(k, s.ks[i]);
      if (damping)
        damping->SetValue(k, s.kd[i]);
      if (type)
        type->SetValue(k, static_cast<int>(s.type[i]));
    }
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkMassSpringAnalysis::GetMasses(vtkDoubleArray* masses)
{
  try
  {
    require(masses != nullptr, "GetMasses: the output array is null");
    this->Prepare();
    const Eigen::VectorXd& m = this->Internals->Model->mass;
    masses->SetNumberOfComponents(1);
    masses->SetNumberOfTuples(m.size());
    for (Eigen::Index i = 0; i < m.size(); ++i)
      masses->SetValue(i, m[i]);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkMassSpringAnalysis::GetPinnedVertices(vtkIntArray* pinned)
{
  try
  {
    require(pinned != nullptr, "GetPinnedVertices: the output array is null");
    this->Prepare();
    const std::vector<int>& p = this->Internals->Model->pinned;
    pinned->SetNumberOfComponents(1);
    pinned->SetNumberOfTuples(static_cast<vtkIdType>(p.size()));
    for (std::size_t k = 0; k < p.size(); ++k)
      pinned->SetValue(static_cast<vtkIdType>(k), p[k]);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkMassSpringAnalysis::GetInitialState(vtkDoubleArray* positions, vtkDoubleArray* velocities)
{
  try
  {
    this->Prepare();
    if (positions)
      WritePoints(this->Internals->Model->x0, positions);
    if (velocities)
      WritePoints(this->Internals->Model->v0, velocities);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkMassSpringAnalysis::Linearize(
  vtkDataArray* x, vtkDataArray* v, vtkDoubleArray* stiffness, vtkDoubleArray* damping)
{
  try
  {
    this->Prepare();
    const cloth::Model& model = *this->Internals->Model;
    const int nv = model.num_vertices();
    const Points xs = x ? ReadState(x, nv, "Linearize: positions") : model.x0;
    const Points vs = v ? ReadState(v, nv, "Linearize: velocities") : Points::Zero(nv, 3);
    cloth::System system(model, this->Internals->Field);
    Eigen::SparseMatrix<double> K, C;
    cloth::linearize(system, 0.0, xs, vs, K, C);
    if (stiffness)
      WriteTriplets(K, stiffness);
    if (damping)
      WriteTriplets(C, damping);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

int vtkMassSpringAnalysis::RunCase(int integrator, double h, vtkIdType steps)
{
  vtkInternals& in = *this->Internals;
  in.Case = cloth::CaseOutcome();
  in.CaseStatus.clear();
  try
  {
    require(integrator >= EXPLICIT_EULER && integrator <= LOCAL_GLOBAL, "RunCase: integrator ",
      integrator, " is not one of 0 (ExplicitEuler) .. 4 (LocalGlobal)");
    require(std::isfinite(h) && h > 0.0, "RunCase: time step h = ", h, " s must be > 0");
    require(steps >= 0, "RunCase: steps = ", steps, " must be >= 0");
    this->Prepare();
    cloth::IntegratorOptions options;
    options.implicit_solve = static_cast<cloth::ImplicitSolve>(this->ImplicitSolver);
    options.max_iterations = this->Iterations;
    options.tolerance = this->Tolerance;
    options.cg_max_iterations = this->CGMaxIterations;
    cloth::DivergenceLimits limits;
    limits.energy_growth = this->EnergyGrowthLimit;
    limits.energy_loss = this->EnergyLossLimit;
    limits.max_strain = this->StrainLimit;
    in.Case = cloth::run_case(*in.Model, in.Field, static_cast<cloth::IntegratorType>(integrator),
      h, static_cast<long>(steps), options, limits);
    in.CaseStatus = in.Case.status.message();
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

bool vtkMassSpringAnalysis::GetCaseDiverged()
{
  return this->Internals->Case.status.diverged;
}

vtkIdType vtkMassSpringAnalysis::GetCaseDivergenceStep()
{
  return static_cast<vtkIdType>(this->Internals->Case.status.step);
}

double vtkMassSpringAnalysis::GetCaseDivergenceTime()
{
  return this->Internals->Case.status.diverged ? this->Internals->Case.status.time : 0.0;
}

const char* vtkMassSpringAnalysis::GetCaseCause()
{
  return this->Internals->Case.status.cause.c_str();
}

const char* vtkMassSpringAnalysis::GetCaseStatus()
{
  return this->Internals->CaseStatus.c_str();
}

vtkIdType vtkMassSpringAnalysis::GetCaseStepsTaken()
{
  return static_cast<vtkIdType>(this->Internals->Case.steps_taken);
}

double vtkMassSpringAnalysis::GetCaseMaxRelativeDrift()
{
  return this->Internals->Case.max_relative_drift;
}

double vtkMassSpringAnalysis::GetCaseMaxEnergyRise()
{
  return this->Internals->Case.max_energy_rise;
}

double vtkMassSpringAnalysis::GetCaseMaxEnergyFall()
{
  return this->Internals->Case.max_energy_fall;
}

double vtkMassSpringAnalysis::GetCaseFinalRelativeDrift()
{
  return this->Internals->Case.final_relative_drift;
}

double vtkMassSpringAnalysis::GetCaseMaxStrain()
{
  return this->Internals->Case.max_strain;
}

vtkIdType vtkMassSpringAnalysis::GetCaseIterations()
{
  return static_cast<vtkIdType>(this->Internals->Case.iterations);
}

double vtkMassSpringAnalysis::GetCaseSeconds()
{
  return this->Internals->Case.seconds;
}

double vtkMassSpringAnalysis::GetCaseFinalTime()
{
  return this->Internals->Case.final_state.t;
}

int vtkMassSpringAnalysis::GetCaseFinalState(vtkDoubleArray* positions, vtkDoubleArray* velocities)
{
  const cloth::State& s = this->Internals->Case.final_state;
  if (s.x.rows() == 0)
  {
    vtkErrorMacro(<< "GetCaseFinalState: no case has run (call RunCase first)");
    return 0;
  }
  if (positions)
    WritePoints(s.x, positions);
  if (velocities)
    WritePoints(s.v, velocities);
  return 1;
}

int vtkMassSpringAnalysis::ComputeStepIterates(int solver, double h, int iterations,
  vtkDataArray* x, vtkDataArray* v, double t, vtkDoubleArray* positions, vtkDoubleArray* seconds,
  vtkDoubleArray* objectives)
{
  this->Internals->FactorizationSeconds = 0.0;
  try
  {
    require(solver >= STEP_LOCAL_GLOBAL && solver <= STEP_CONJUGATE_GRADIENTS,
      "ComputeStepIterates: solver ", solver,
      " is not one of 0 (LocalGlobal), 1 (Newton), 2 (ConjugateGradients)");
    require(std::isfinite(t), "ComputeStepIterates: time t = ", t, " is not finite");
    this->Prepare();
    const cloth::Model& model = *this->Internals->Model;
    const int nv = model.num_vertices();
    cloth::State state;
    state.x = x ? ReadState(x, nv, "ComputeStepIterates: positions") : model.x0;
    state.v = v ? ReadState(v, nv, "ComputeStepIterates: velocities") : model.v0;
    state.t = t;
    cloth::System system(model, this->Internals->Field);
    cloth::IntegratorOptions options;
    options.cg_max_iterations = this->CGMaxIterations;
    const cloth::StepIterates it = cloth::implicit_step_iterates(
      system, state, h, static_cast<cloth::StepSolver>(solver), iterations, options);
    if (positions)
    {
      positions->SetNumberOfComponents(3 * nv);
      positions->SetNumberOfTuples(static_cast<vtkIdType>(it.positions.size()));
      for (std::size_t k = 0; k < it.positions.size(); ++k)
        for (int i = 0; i < nv; ++i)
          for (int d = 0; d < 3; ++d)
            positions->SetTypedComponent(static_cast<vtkIdType>(k), 3 * i + d, it.positions[k](i, d));
    }
    if (seconds)
    {
      seconds->SetNumberOfComponents(1);
      seconds->SetNumberOfTuples(static_cast<vtkIdType>(it.seconds.size()));
      for (std::size_t k = 0; k < it.seconds.size(); ++k)
        seconds->SetValue(static_cast<vtkIdType>(k), it.seconds[k]);
    }
    if (objectives)
    {
      objectives->SetNumberOfComponents(1);
      objectives->SetNumberOfTuples(static_cast<vtkIdType>(it.objectives.size()));
      for (std::size_t k = 0; k < it.objectives.size(); ++k)
        objectives->SetValue(static_cast<vtkIdType>(k), it.objectives[k]);
    }
    this->Internals->FactorizationSeconds = it.factorization_seconds;
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
}

double vtkMassSpringAnalysis::GetFactorizationSeconds()
{
  return this->Internals->FactorizationSeconds;
}

void vtkMassSpringAnalysis::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << (this->Internals->Input ? "polydata" : "grid") << "\n";
  os << indent << "ImplicitSolver: " << this->ImplicitSolver << "\n";
  os << indent << "CGMaxIterations: " << this->CGMaxIterations << "\n";
  os << indent << "EnergyGrowthLimit: " << this->EnergyGrowthLimit << "\n";
  os << indent << "EnergyLossLimit: " << this->EnergyLossLimit << "\n";
  os << indent << "StrainLimit: " << this->StrainLimit << "\n";
  vtkMassSpringClothPrintSharedProperties(this, os, indent);
}
