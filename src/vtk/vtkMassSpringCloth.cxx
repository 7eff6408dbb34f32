#include "vtkMassSpringCloth.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "private/vtkMassSpringClothScene.h"

#include <algorithm>
#include <chrono>
#include <ctime>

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

int vtkMassSpringCloth::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkInformation* tableInfo = outputVector->GetInformationObject(1);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  vtkTable* table = vtkTable::GetData(tableInfo);
  vtkInternals& internals = *this->Internals;

  // The simulation is not distributed: it runs on piece 0, other pieces stay empty.
  if (glue::is_secondary_piece(outputVector))
  {
    return 1;
  }
  const int update = this->UpdateScene(inputVector, { this->Integrator });
  if (update == 0)
  {
    return 0;
  }
  if (update == 2)
  {
    internals.Output.reset();
  }
  vtkScene& scene = *this->Scene;
  const glue::ClothSettings& settings = scene.Settings;

  const double requested = glue::requested_time(request, outputVector);
  const double duration = settings.frame_duration();
  const int k = glue::frame_at(requested, duration, settings.frames);

  glue::FrameCache& cache = *scene.Caches.front();
  // Wall clock and process CPU time (all threads) of the parts, for GetLastRequestTimes.
  using Clock = std::chrono::steady_clock;
  auto cpu_now = []() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; };
  const Clock::time_point wall0 = Clock::now();
  const double cpu0 = cpu_now();
  const double copy_wall0 = cache.copy_seconds(), copy_cpu0 = cache.copy_cpu_seconds();
  std::fill(this->LastRequestTimes, this->LastRequestTimes + 6, 0.0);
  bool completed = true;
  try
  {
    completed = cache.advance(k, [this](long done, long needed) {
      this->UpdateProgress(static_cast<double>(done) / static_cast<double>(needed));
      return !this->CheckAbort();
    });
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "simulation failed: " << e.what());
    scene.Reset();
    return 0;
  }
  const Clock::time_point wall1 = Clock::now();
  const double cpu1 = cpu_now();
  const double copy_wall = cache.copy_seconds() - copy_wall0;
  const double copy_cpu = cache.copy_cpu_seconds() - copy_cpu0;
  this->LastRequestTimes[0] = std::chrono::duration<double>(wall1 - wall0).count() - copy_wall;
  this->LastRequestTimes[1] = copy_wall;
  this->LastRequestTimes[3] = (cpu1 - cpu0) - copy_cpu;
  this->LastRequestTimes[4] = copy_cpu;
  scene.Status = cache.status().message();
  if (!completed)
  {
    return 1;
  }

  const int shown = std::min(k, cache.last_frame());
  const std::string status = shown < k ? cache.status().message() : std::string("ok");
  try
  {
    glue::OutputArrays arrays;
    arrays.force = this->ComputeForce != 0;
    arrays.cell_diagnostics = this->ComputeCellDiagnostics != 0;
    internals.Output.fill(output, *scene.Scene, cache.system(), cache.frame(shown), shown,
      status, cache.steps_taken(), arrays);
    glue::add_energy_columns(table, cache, shown, shown + 1, "", true);
    glue::add_field_string(table->GetFieldData(), "Status", status);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "output failed: " << e.what());
    output->Initialize();
    table->Initialize();
    return 0;
  }
  const double time = k * duration;
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), time);
  table->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), time);
  this->LastRequestTimes[2] = std::chrono::duration<double>(Clock::now() - wall1).count();
  this->LastRequestTimes[5] = cpu_now() - cpu1;
  this->UpdateProgress(1.0);
  return 1;
}

void vtkMassSpringCloth::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Integrator: " << this->Integrator << "\n";
  os << indent << "ComputeForce: " << this->ComputeForce << "\n";
  os << indent << "ComputeCellDiagnostics: " << this->ComputeCellDiagnostics << "\n";
}
