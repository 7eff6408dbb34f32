#include "vtkMassSpringClothComparison.h"

#include "vtkCompositeDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "private/vtkMassSpringClothScene.h"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace glue = animkit::vtkglue;

namespace
{

// "Name: status" of each cache, joined by "; ".
std::string JoinedStatus(const std::vector<std::unique_ptr<glue::FrameCache>>& caches)
{
  std::string status;
  for (const auto& cache : caches)
  {
    if (!status.empty())
    {
      status += "; ";
    }
    status += animkit::cloth::to_string(cache->type());
    status += ": " + cache->status().message();
  }
  return status;
}

} // namespace

vtkStandardNewMacro(vtkMassSpringClothComparison);

vtkMassSpringClothComparison::vtkMassSpringClothComparison()
  : CompareExplicitEuler(1)
  , CompareSymplecticEuler(1)
  , CompareRK4(1)
  , CompareImplicitEuler(1)
  , CompareLocalGlobal(1)
{
}

vtkMassSpringClothComparison::~vtkMassSpringClothComparison() = default;

vtkMultiBlockDataSet* vtkMassSpringClothComparison::GetOutput()
{
  return this->GetOutput(0);
}

vtkMultiBlockDataSet* vtkMassSpringClothComparison::GetOutput(int port)
{
  return vtkMultiBlockDataSet::SafeDownCast(this->GetOutputDataObject(port));
}

int vtkMassSpringClothComparison::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 1 ? "vtkTable" : "vtkMultiBlockDataSet");
  return 1;
}

bool vtkMassSpringClothComparison::SelectIntegrators(std::vector<int>& integrators)
{
  using animkit::cloth::IntegratorType;
  const std::pair<vtkTypeBool, IntegratorType> selection[] = {
    { this->CompareExplicitEuler, IntegratorType::ExplicitEuler },
    { this->CompareSymplecticEuler, IntegratorType::SymplecticEuler },
    { this->CompareRK4, IntegratorType::RK4 },
    { this->CompareImplicitEuler, IntegratorType::ImplicitEuler },
    { this->CompareLocalGlobal, IntegratorType::LocalGlobal },
  };
  integrators.clear();
  for (const auto& entry : selection)
  {
    if (entry.first)
    {
      integrators.push_back(static_cast<int>(entry.second));
    }
  }
  if (integrators.empty())
  {
    vtkErrorMacro(<< "no integrator selected: turn on at least one Compare* property");
    return false;
  }
  return true;
}

bool vtkMassSpringClothComparison::AdvanceTo(int k)
{
  vtkScene& scene = *this->Scene;
  // Progress on one scale over all integrators, each advanced in turn.
  const std::size_t count = scene.Caches.size();
  bool completed = true;
  for (std::size_t i = 0; i < count && completed; ++i)
  {
    completed = scene.Caches[i]->advance(k, [this, i, count](long done, long needed) {
      this->UpdateProgress(
        (static_cast<double>(i) + static_cast<double>(done) / static_cast<double>(needed)) /
        static_cast<double>(count));
      return !this->CheckAbort();
    });
  }
  scene.Status = JoinedStatus(scene.Caches);
  return completed;
}

void vtkMassSpringClothComparison::FillOutputs(int k, vtkDataObject* outputObject, vtkTable* table)
{
  vtkScene& scene = *this->Scene;
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::SafeDownCast(outputObject);
  const std::size_t count = scene.Caches.size();
  const double duration = scene.Settings.frame_duration();
  output->SetNumberOfBlocks(static_cast<unsigned int>(count));
  vtkNew<vtkDoubleArray> time;
  time->SetName("Time");
  time->SetNumberOfTuples(k + 1);
  for (int f = 0; f <= k; ++f)
  {
    time->SetValue(f, f * duration);
  }
  table->AddColumn(time);
  vtkNew<vtkStringArray> names;
  names->SetName("Integrator");
  vtkNew<vtkStringArray> statuses;
  statuses->SetName("Status");
  for (std::size_t i = 0; i < count; ++i)
  {
    const glue::FrameCache& cache = *scene.Caches[i];
    const std::string name = animkit::cloth::to_string(cache.type());
    const int shown = std::min(k, cache.last_frame());
    const std::string status = shown < k ? cache.status().message() : std::string("ok");
    vtkNew<vtkPolyData> cloth;
    glue::fill_cloth(cloth, *scene.Scene, cache.system(), cache.frame(shown), shown, status,
      cache.steps_taken());
    const auto block = static_cast<unsigned int>(i);
    output->SetBlock(block, cloth);
    output->GetMetaData(block)->Set(vtkCompositeDataSet::NAME(), name.c_str());
    glue::add_energy_columns(table, cache, shown, k + 1, "_" + name, false);
    names->InsertNextValue(name);
    statuses->InsertNextValue(status);
  }
  table->GetFieldData()->AddArray(names);
  table->GetFieldData()->AddArray(statuses);
}

void vtkMassSpringClothComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CompareExplicitEuler: " << this->CompareExplicitEuler << "\n";
  os << indent << "CompareSymplecticEuler: " << this->CompareSymplecticEuler << "\n";
  os << indent << "CompareRK4: " << this->CompareRK4 << "\n";
  os << indent << "CompareImplicitEuler: " << this->CompareImplicitEuler << "\n";
  os << indent << "CompareLocalGlobal: " << this->CompareLocalGlobal << "\n";
}
