#include "vtkMassSpringClothBase.h"

#include "vtkAlgorithmOutput.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "private/vtkMassSpringClothScene.h"

#include <algorithm>
#include <exception>

namespace glue = animkit::vtkglue;

vtkMassSpringClothBase::vtkMassSpringClothBase()
  : ImplicitSolver(BARAFF_WITKIN_CG)
  , TimeStep(5e-4)
  , Substeps(40)
  , NumberOfFrames(100)
  , GustAmplitude(0.0)
  , GustFrequency(0.0)
  , Thickness(0.01)
  , Friction(0.2)
  , GroundPlane(0)
  , GroundOrigin{ 0.0, 0.0, -1.0 }
  , GroundNormal{ 0.0, 0.0, 1.0 }
  , Sphere(0)
  , SphereCenter{ 0.5, 0.5, -0.5 }
  , SphereRadius(0.25)
  , Scene(new vtkScene)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
}

vtkMassSpringClothBase::~vtkMassSpringClothBase()
{
  delete this->Scene;
}

void vtkMassSpringClothBase::AddObstacleConnection(vtkAlgorithmOutput* output)
{
  this->AddInputConnection(1, output);
}

void vtkMassSpringClothBase::RemoveAllObstacles()
{
  this->SetInputConnection(1, nullptr);
}

long long vtkMassSpringClothBase::GetNumberOfStepsTaken()
{
  long long steps = 0;
  for (const auto& cache : this->Scene->Caches)
  {
    steps += cache->steps_taken();
  }
  return steps;
}

int vtkMassSpringClothBase::GetNumberOfCachedFrames()
{
  int frames = 0;
  for (std::size_t i = 0; i < this->Scene->Caches.size(); ++i)
  {
    const int n = this->Scene->Caches[i]->last_frame() + 1;
    frames = i == 0 ? n : std::min(frames, n);
  }
  return frames;
}

const char* vtkMassSpringClothBase::GetStatus()
{
  return this->Scene->Status.c_str();
}

int vtkMassSpringClothBase::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  }
  return 1;
}

int vtkMassSpringClothBase::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  const double duration = this->Substeps * this->TimeStep;
  for (int port = 0; port < 2; ++port)
  {
    glue::advertise_times(outputVector->GetInformationObject(port), duration, this->NumberOfFrames);
  }
  return 1;
}

int vtkMassSpringClothBase::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  glue::request_whole_inputs(inputVector, 2);
  return 1;
}

int vtkMassSpringClothBase::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The simulation is not distributed: it runs on piece 0, other pieces stay empty.
  if (glue::is_secondary_piece(outputVector))
  {
    return 1;
  }
  vtkScene& scene = *this->Scene;
  std::vector<int> integrators;
  if (!this->SelectIntegrators(integrators))
  {
    scene.Reset();
    return 0;
  }
  const int update = this->UpdateScene(inputVector, integrators);
  if (update == 0)
  {
    return 0;
  }
  if (update == 2)
  {
    this->SceneChanged();
  }

  const double duration = scene.Settings.frame_duration();
  const int k =
    glue::frame_at(glue::requested_time(request, outputVector), duration, scene.Settings.frames);
  try
  {
    if (!this->AdvanceTo(k))
    {
      return 1;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "simulation failed: " << e.what());
    scene.Reset();
    return 0;
  }

  vtkDataObject* output = vtkDataObject::GetData(outputVector, 0);
  vtkTable* table = vtkTable::GetData(outputVector, 1);
  try
  {
    this->FillOutputs(k, output, table);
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
  this->UpdateProgress(1.0);
  return 1;
}

int vtkMassSpringClothBase::UpdateScene(
  vtkInformationVector** inputVector, const std::vector<int>& integrators)
{
  vtkScene& scene = *this->Scene;
  vtkPolyData* input = nullptr;
  std::vector<vtkMTimeType> inputTimes;
  if (inputVector[0]->GetNumberOfInformationObjects() > 0)
  {
    input = vtkPolyData::GetData(inputVector[0], 0);
    inputTimes.push_back(input ? input->GetMTime() : 0);
  }
  std::vector<vtkPolyData*> obstacles;
  for (int i = 0; i < inputVector[1]->GetNumberOfInformationObjects(); ++i)
  {
    vtkPolyData* obstacle = vtkPolyData::GetData(inputVector[1], i);
    if (!obstacle)
    {
      vtkErrorMacro(<< "obstacle " << i << " (input port 1, connection " << i
                    << ") is not polydata");
      scene.Reset();
      return 0;
    }
    obstacles.push_back(obstacle);
    inputTimes.push_back(obstacle->GetMTime());
  }

  scene.Settings = glue::gather_settings(this);
  std::vector<double> key = glue::fingerprint(scene.Settings);
  key.insert(key.end(), integrators.begin(), integrators.end());
  if (!scene.Caches.empty() && scene.Key == key && scene.InputTimes == inputTimes)
  {
    return 1;
  }
  scene.Reset();
  try
  {
    scene.Scene =
      std::make_unique<glue::ClothScene>(glue::build_scene(input, obstacles, scene.Settings));
    for (int type : integrators)
    {
      scene.Caches.push_back(std::make_unique<glue::FrameCache>(
        *scene.Scene, scene.Settings, static_cast<animkit::cloth::IntegratorType>(type)));
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    scene.Reset();
    return 0;
  }
  scene.Key = key;
  scene.InputTimes = inputTimes;
  return 2;
}

void vtkMassSpringClothBase::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  auto vec3 = [&os](const double v[3]) { os << v[0] << " " << v[1] << " " << v[2] << "\n"; };
  os << indent << "ImplicitSolver: " << this->ImplicitSolver << "\n";
  os << indent << "TimeStep: " << this->TimeStep << "\n";
  os << indent << "Substeps: " << this->Substeps << "\n";
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
  vtkMassSpringClothPrintSharedProperties(this, os, indent);
  os << indent << "GustAmplitude: " << this->GustAmplitude << "\n";
  os << indent << "GustFrequency: " << this->GustFrequency << "\n";
  os << indent << "Thickness: " << this->Thickness << "\n";
  os << indent << "Friction: " << this->Friction << "\n";
  os << indent << "GroundPlane: " << this->GroundPlane << "\n";
  os << indent << "GroundOrigin: ";
  vec3(this->GroundOrigin);
  os << indent << "GroundNormal: ";
  vec3(this->GroundNormal);
  os << indent << "Sphere: " << this->Sphere << "\n";
  os << indent << "SphereCenter: ";
  vec3(this->SphereCenter);
  os << indent << "SphereRadius: " << this->SphereRadius << "\n";
  os << indent << "Status: " << this->Scene->Status << "\n";
}
