#include "vtkMassSpringCloth.h"

#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "private/vtkMassSpringClothScene.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

namespace glue = animkit::vtkglue;

struct vtkMassSpringCloth::vtkInternals
{
  glue::ClothOutput Output;  // the cloth output's arrays, kept between frames of one scene
};

vtkStandardNewMacro(vtkMassSpringCloth);

vtkMassSpringCloth::vtkMassSpringCloth()
  : Integrator(SYMPLECTIC_EULER)
  , ComputeForce(1)
  , ComputeCellDiagnostics(1)
  , LastRequestTimes{ 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }
  , Internals(new vtkInternals)
{
}

vtkMassSpringCloth::~vtkMassSpringCloth()
{
  delete this->Internals;
}

int vtkMassSpringCloth::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
    return 1;
  }
  return this->Superclass::FillOutputPortInformation(port, info);
}

bool vtkMassSpringCloth::SelectIntegrators(std::vector<int>& integrators)
{
  integrators.assign(1, this->Integrator);
  return true;
}

void vtkMassSpringCloth::SceneChanged()
{
  this->Internals->Output.reset();
}

namespace
{
// Process CPU time (s, all threads).
double CpuSeconds()
{
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}
} // namespace

bool vtkMassSpringCloth::AdvanceTo(int k)
{
  glue::FrameCache& cache = *this->Scene->Caches.front();
  // Wall clock and process CPU time of the steps and of the copies, for GetLastRequestTimes.
  std::fill(this->LastRequestTimes, this->LastRequestTimes + 6, 0.0);
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  const double copy_wall0 = cache.copy_seconds(), copy_cpu0 = cache.copy_cpu_seconds();
  const bool completed = cache.advance(k, [this](long done, long needed) {
    this->UpdateProgress(static_cast<double>(done) / static_cast<double>(needed));
    return !this->CheckAbort();
  });
  const double copy_wall = cache.copy_seconds() - copy_wall0;
  const double copy_cpu = cache.copy_cpu_seconds() - copy_cpu0;
  this->LastRequestTimes[0] =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() - copy_wall;
  this->LastRequestTimes[1] = copy_wall;
  this->LastRequestTimes[3] = (CpuSeconds() - cpu0) - copy_cpu;
  this->LastRequestTimes[4] = copy_cpu;
  this->Scene->Status = cache.status().message();
  return completed;
}

void vtkMassSpringCloth::FillOutputs(int k, vtkDataObject* outputObject, vtkTable* table)
{
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  const glue::FrameCache& cache = *this->Scene->Caches.front();
  const int shown = std::min(k, cache.last_frame());
  const std::string status = shown < k ? cache.status().message() : std::string("ok");
  glue::OutputArrays arrays;
  arrays.force = this->ComputeForce != 0;
  arrays.cell_diagnostics = this->ComputeCellDiagnostics != 0;
  this->Internals->Output.fill(vtkPolyData::SafeDownCast(outputObject), *this->Scene->Scene,
    cache.system(), cache.frame(shown), shown, status, cache.steps_taken(), arrays);
  glue::add_energy_columns(table, cache, shown, shown + 1, "", true);
  glue::add_field_string(table->GetFieldData(), "Status", status);
  this->LastRequestTimes[2] =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  this->LastRequestTimes[5] = CpuSeconds() - cpu0;
}

void vtkMassSpringCloth::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Integrator: " << this->Integrator << "\n";
  os << indent << "ComputeForce: " << this->ComputeForce << "\n";
  os << indent << "ComputeCellDiagnostics: " << this->ComputeCellDiagnostics << "\n";
}
