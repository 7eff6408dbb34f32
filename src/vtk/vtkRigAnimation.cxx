#include "vtkRigAnimation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "vtkAlgorithmOutput.h"
#include "vtkBlendShapeFilter.h"
#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLinearBlendSkinning.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "keyframe/quaternion_track.h"
#include "keyframe/track.h"
#include "private/vtkAnimKitSkeletonIO.h"

vtkStandardNewMacro(vtkRigAnimation);

namespace
{

// Collects the first ErrorEvent message of the blendshape and skinning steps.
struct ErrorCatcher
{
  std::string Message;
  vtkNew<vtkCallbackCommand> Command;

  ErrorCatcher()
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* self = static_cast<ErrorCatcher*>(client);
      const char* text = static_cast<const char*>(call);
      if (self->Message.empty() && text)
      {
        self->Message = text;
      }
    });
  }
};

vtkDataObject* Block(vtkMultiBlockDataSet* rig, const char* name, unsigned int fallback)
{
  for (unsigned int b = 0; b < rig->GetNumberOfBlocks(); ++b)
  {
    if (rig->HasMetaData(b) && rig->GetMetaData(b)->Has(vtkCompositeDataSet::NAME()) &&
      std::string(rig->GetMetaData(b)->Get(vtkCompositeDataSet::NAME())) == name)
    {
      return rig->GetBlock(b);
    }
  }
  return fallback < rig->GetNumberOfBlocks() ? rig->GetBlock(fallback) : nullptr;
}

// True when the two poses hold bitwise the same rotations and translations.
bool SamePose(const animkit::Pose& a, const animkit::Pose& b)
{
  if (a.rotations.size() != b.rotations.size() || a.translations.size() != b.translations.size())
  {
    return false;
  }
  for (std::size_t j = 0; j < a.rotations.size(); ++j)
  {
    if (a.rotations[j].coeffs() != b.rotations[j].coeffs())
      return false;
  }
  for (std::size_t j = 0; j < a.translations.size(); ++j)
  {
    if (a.translations[j] != b.translations[j])
      return false;
  }
  return true;
}

int IntSetting(vtkFieldData* fd, const char* name, int fallback)
{
  vtkDataArray* a = fd->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? static_cast<int>(a->GetComponent(0, 0)) : fallback;
}

// Keys of one track: (time, values), sorted by time; of keys at the same time the last one wins.
using Keys = std::vector<std::pair<double, std::vector<double>>>;

std::map<int, Keys> GroupKeys(vtkFieldData* fd, const char* name, int components, int count, const char* what)
{
  std::map<int, Keys> tracks;
  vtkDataArray* a = fd->GetArray(name);
  if (!a)
  {
    return tracks;
  }
  if (a->GetNumberOfComponents() != components)
  {
    animkit::fail("rig: field array '", name, "' of the Skeleton block has ", a->GetNumberOfComponents(),
      " components, expected ", components);
  }
  for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k)
  {
    std::vector<double> v(static_cast<std::size_t>(components));
    a->GetTuple(k, v.data());
    const double index = v[0];
    if (!(index >= 0 && index < count && index == std::floor(index)))
    {
      animkit::fail("rig: key ", k, " of '", name, "' names ", what, " ", index, "; the rig has ", count);
    }
    if (!std::isfinite(v[1]))
    {
      animkit::fail("rig: key ", k, " of '", name, "' has a non-finite time");
    }
    tracks[static_cast<int>(index)].push_back({ v[1], std::vector<double>(v.begin() + 2, v.end()) });
  }
  for (auto& entry : tracks)
  {
    Keys& keys = entry.second;
    std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Keys unique;
    for (const auto& key : keys)
    {
      if (!unique.empty() && unique.back().first == key.first)
      {
        unique.back() = key;
      }
      else
      {
        unique.push_back(key);
      }
    }
    keys = unique;
  }
  return tracks;
}

} // namespace

struct vtkRigAnimation::Internals
{
  vtkDataObject* Rig = nullptr;
  vtkMTimeType RigTime = 0;
  bool Ready = false;

  vtkSmartPointer<vtkPolyData> Mesh;
  std::vector<vtkSmartPointer<vtkPolyData>> Targets;
  animkit::Skeleton Skeleton;
  std::map<int, animkit::QuaternionTrack> Rotations;
  std::map<int, animkit::KeyframeTrack> Translations;
  std::map<int, animkit::KeyframeTrack> Weights;
  double Range[2] = { 0.0, 0.0 };
  bool HasKeys = false;

  // The two steps: the filters' own computation (BlendArrays, SkinArrays) with their settings and
  // caches, called directly (the filter objects are in no pipeline, so a frame costs this filter's
  // executive pass only).
  vtkNew<vtkBlendShapeFilter> Blend;
  vtkNew<vtkLinearBlendSkinning> Skin;
  std::vector<vtkPolyData*> TargetData;
  vtkNew<vtkPolyData> Posed;
  // The two steps' results: the filters' own arrays, assembled into this filter's output (no
  // intermediate polydata).
  vtkBlendShapeFilter::BlendedArrays Blended;
  vtkLinearBlendSkinning::SkinnedArrays Skinned;
  ErrorCatcher Errors;
  // What Blended and Skinned were computed from (the MTimes of the step's settings and inputs), as
  // a pipeline would keep a filter's output while neither changes: a frame that changes the pose
  // only reuses the blend, one that changes nothing reuses the skinned arrays.
  bool BlendValid = false;
  vtkMTimeType BlendTime = 0;
  bool SkinValid = false;
  vtkDataArray* SkinNormals = nullptr;
  vtkMTimeType SkinTime = 0;
  std::vector<double> Evaluated;
  // The pose last written to Posed: an unchanged pose (a rig keyed in its blendshape weights only,
  // or a time between two constant keys) leaves Posed unmodified, so the skinning filter keeps its
  // bone matrices.
  bool PoseValid = false;
  animkit::Pose LastPose;

  Internals()
  {
    this->Blend->AddObserver(vtkCommand::ErrorEvent, this->Errors.Command);
    this->Skin->AddObserver(vtkCommand::ErrorEvent, this->Errors.Command);
  }

  // (Re)reads the rig when the input changed; throws animkit::Error on malformed input.
  void Load(vtkMultiBlockDataSet* rig)
  {
    if (this->Ready && rig == this->Rig && rig->GetMTime() == this->RigTime)
    {
      return;
    }
    this->Ready = false;
    this->PoseValid = false;
    this->BlendValid = false;
    this->SkinValid = false;
    vtkPolyData* mesh = vtkPolyData::SafeDownCast(Block(rig, animkit::vtkio::kRigMeshBlock, 0));
    vtkPolyData* skeleton = vtkPolyData::SafeDownCast(Block(rig, animkit::vtkio::kRigSkeletonBlock, 1));
    if (!mesh)
    {
      animkit::fail("rig: no polydata block '", animkit::vtkio::kRigMeshBlock, "' (block 0)");
    }
    if (!skeleton)
    {
      animkit::fail("rig: no polydata block '", animkit::vtkio::kRigSkeletonBlock, "' (block 1)");
    }
    this->Skeleton = animkit::vtkio::SkeletonFromPolyData(skeleton);
    this->Mesh = vtkSmartPointer<vtkPolyData>::New();
    this->Mesh->ShallowCopy(mesh);
    this->Targets.clear();
    if (auto* shapes = vtkMultiBlockDataSet::SafeDownCast(Block(rig, animkit::vtkio::kRigBlendShapesBlock, 2)))
    {
      for (unsigned int b = 0; b < shapes->GetNumberOfBlocks(); ++b)
      {
        vtkPolyData* t = vtkPolyData::SafeDownCast(shapes->GetBlock(b));
        if (!t)
        {
          animkit::fail("rig: block ", b, " of '", animkit::vtkio::kRigBlendShapesBlock, "' is not polydata");
        }
        auto copy = vtkSmartPointer<vtkPolyData>::New();
        copy->ShallowCopy(t);
        this->Targets.push_back(copy);
      }
    }

    vtkFieldData* fd = skeleton->GetFieldData();
    const int rotMode = IntSetting(fd, animkit::vtkio::kRotationInterpolation, 1);
    const int valueMode = IntSetting(fd, animkit::vtkio::kValueInterpolation, 2);
    const bool cycle = IntSetting(fd, animkit::vtkio::kCycle, 0) != 0;
    const animkit::RotationInterpolation rmode = rotMode == 0 ? animkit::RotationInterpolation::Constant
      : rotMode == 2                                          ? animkit::RotationInterpolation::Squad
                                                              : animkit::RotationInterpolation::Slerp;
    const animkit::Interpolation vmode = valueMode == 0 ? animkit::Interpolation::Constant
      : valueMode == 1                                  ? animkit::Interpolation::Linear
                                                        : animkit::Interpolation::CatmullRom;
    const animkit::Extrapolation ex = cycle ? animkit::Extrapolation::Cycle : animkit::Extrapolation::Constant;
    const int joints = this->Skeleton.joint_count();
    const int targets = static_cast<int>(this->Targets.size());

    this->Rotations.clear();
    this->Translations.clear();
    this->Weights.clear();
    this->HasKeys = false;
    auto extend = [this](const Keys& keys) {
      for (const auto& key : keys)
      {
        this->Range[0] = this->HasKeys ? std::min(this->Range[0], key.first) : key.first;
        this->Range[1] = this->HasKeys ? std::max(this->Range[1], key.first) : key.first;
        this->HasKeys = true;
      }
    };
    for (const auto& entry : GroupKeys(fd, animkit::vtkio::kJointRotationKeys, 6, joints, "joint"))
    {
      animkit::QuaternionTrack& track = this->Rotations.try_emplace(entry.first, rmode).first->second;
      for (const auto& key : entry.second)
      {
        track.add_key(key.first, animkit::Quat(key.second[0], key.second[1], key.second[2], key.second[3]));
      }
      track.set_extrapolation(ex, ex);
      extend(entry.second);
    }
    for (const auto& entry : GroupKeys(fd, animkit::vtkio::kJointTranslationKeys, 5, joints, "joint"))
    {
      animkit::KeyframeTrack& track = this->Translations.try_emplace(entry.first, 3, vmode).first->second;
      for (const auto& key : entry.second)
      {
        track.add_key(key.first, Eigen::Vector3d(key.second[0], key.second[1], key.second[2]));
      }
      track.set_extrapolation(ex, ex);
      extend(entry.second);
    }
    for (const auto& entry : GroupKeys(fd, animkit::vtkio::kBlendShapeWeightKeys, 3, targets, "target"))
    {
      animkit::KeyframeTrack& track = this->Weights.try_emplace(entry.first, 1, vmode).first->second;
      for (const auto& key : entry.second)
      {
        track.add_key(key.first, key.second[0]);
      }
      track.set_extrapolation(ex, ex);
      extend(entry.second);
    }

    this->TargetData.clear();
    for (const auto& t : this->Targets)
    {
      this->TargetData.push_back(t);
    }
    this->Rig = rig;
    this->RigTime = rig->GetMTime();
    this->Ready = true;
  }
};

vtkRigAnimation::vtkRigAnimation()
  : Impl(new Internals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

vtkRigAnimation::~vtkRigAnimation()
{
  delete this->Impl;
}

vtkExecutive* vtkRigAnimation::CreateDefaultExecutive()
{
  return vtkStreamingDemandDrivenPipeline::New();
}

int vtkRigAnimation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
  return 1;
}

int vtkRigAnimation::GetNumberOfEvaluatedWeights()
{
  return static_cast<int>(this->Impl->Evaluated.size());
}

double vtkRigAnimation::GetEvaluatedWeight(int index)
{
  return index >= 0 && index < this->GetNumberOfEvaluatedWeights() ? this->Impl->Evaluated[index] : 0.0;
}

int vtkRigAnimation::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The time range lives in the rig's data: bring the input up to date to read its keys.
  if (vtkAlgorithm* producer = this->GetInputAlgorithm(0, 0))
  {
    producer->Update(this->GetInputConnection(0, 0)->GetIndex());
  }
  vtkMultiBlockDataSet* rig = vtkMultiBlockDataSet::GetData(inputVector[0], 0);
  double range[2] = { 0.0, 0.0 };
  bool hasRange = false;
  if (rig)
  {
    try
    {
      this->Impl->Load(rig);
      if (this->Impl->HasKeys)
      {
        range[0] = this->Impl->Range[0];
        range[1] = this->Impl->Range[1];
        hasRange = true;
      }
    }
    catch (const animkit::Error&)
    {
      // Reported by RequestData.
      this->Impl->Ready = false;
    }
  }
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()))
  {
    const double* r = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    range[0] = hasRange ? std::min(range[0], r[0]) : r[0];
    range[1] = hasRange ? std::max(range[1], r[1]) : r[1];
    hasRange = true;
  }
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* outInfo = outputVector->GetInformationObject(port);
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    if (!hasRange)
    {
      continue;
    }
    outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    const int frames = std::max(1, static_cast<int>(std::ceil((range[1] - range[0]) * this->FramesPerSecond - 1e-9)));
    std::vector<double> steps(static_cast<std::size_t>(frames + 1));
    for (int f = 0; f <= frames; ++f)
    {
      steps[f] = f == frames ? range[1] : range[0] + f / this->FramesPerSecond;
    }
    if (range[1] == range[0])
    {
      steps.resize(1);
    }
    outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), static_cast<int>(steps.size()));
  }
  return 1;
}

int vtkRigAnimation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMultiBlockDataSet* rig = vtkMultiBlockDataSet::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  // (The executive has initialized both outputs.)
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* skeletonOut = vtkPolyData::GetData(outputVector, 1);
  if (!rig)
  {
    vtkErrorMacro(<< "no rig (vtkMultiBlockDataSet) on input port 0");
    return 0;
  }
  double time = 0.0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    time = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  Internals& impl = *this->Impl;
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  const Clock::time_point start = Clock::now();
  this->LastRequestTimes[0] = this->LastRequestTimes[1] = this->LastRequestTimes[2] = 0.0;
  try
  {
    impl.Load(rig);
    animkit::Pose pose = impl.Skeleton.bind_pose();
    for (const auto& entry : impl.Rotations)
    {
      const int j = entry.first;
      pose.rotations[j] = (impl.Skeleton.bind_rotations[j] * entry.second.evaluate(time)).normalized();
    }
    for (const auto& entry : impl.Translations)
    {
      const Eigen::VectorXd d = entry.second.evaluate(time);
      pose.translations[entry.first] += animkit::Vec3(d[0], d[1], d[2]);
    }
    if (!impl.PoseValid || !SamePose(pose, impl.LastPose))
    {
      impl.PoseValid = false;
      animkit::vtkio::SkeletonToPolyData(impl.Skeleton, pose, impl.Posed);
      impl.Posed->Modified();
      impl.SkinValid = false;
      impl.LastPose = pose;
      impl.PoseValid = true;
    }

    impl.Evaluated.assign(impl.Targets.size(), 0.0);
    for (const auto& entry : impl.Weights)
    {
      impl.Evaluated[entry.first] = entry.second.evaluate_scalar(time);
    }
    if (!impl.Targets.empty())
    {
      for (std::size_t i = 0; i < impl.Targets.size(); ++i)
      {
        if (impl.Blend->GetWeight(static_cast<int>(i)) != impl.Evaluated[i])
        {
          impl.Blend->SetWeight(static_cast<int>(i), impl.Evaluated[i]);
        }
      }
      impl.Blend->SetComputeNormals(this->ComputeNormals);
    }
    impl.Skin->SetMethod(this->SkinningMethod);
    impl.Skin->SetTransformNormals(this->ComputeNormals);
    impl.Errors.Message.clear();
    vtkPolyData* mesh = impl.Mesh;
    const bool blends = !impl.Targets.empty();
    if (blends && (!impl.BlendValid || impl.BlendTime != impl.Blend->GetMTime()))
    {
      impl.BlendValid = false;
      impl.SkinValid = false;
      const Clock::time_point t0 = Clock::now();
      if (!impl.Blend->BlendArrays(
            mesh, impl.TargetData.data(), static_cast<int>(impl.TargetData.size()), time, impl.Blended))
      {
        vtkErrorMacro(<< impl.Errors.Message);
        return 0;
      }
      impl.BlendTime = impl.Blend->GetMTime();
      impl.BlendValid = true;
      this->LastRequestTimes[0] = seconds(t0, Clock::now());
    }
    // What the skinning filter would read from the blendshape filter's output: the blended points,
    // and with ComputeNormals the normals (the recomputed ones when blending).
    vtkDataArray* points =
      blends ? impl.Blended.Points->GetData() : (mesh->GetPoints() ? mesh->GetPoints()->GetData() : nullptr);
    vtkDataArray* normals = nullptr;
    if (this->ComputeNormals)
    {
      normals = blends && impl.Blended.Normals ? impl.Blended.Normals : mesh->GetPointData()->GetNormals();
    }
    if (!impl.SkinValid || impl.SkinNormals != normals || impl.SkinTime != impl.Skin->GetMTime())
    {
      impl.SkinValid = false;
      const Clock::time_point t0 = Clock::now();
      if (!impl.Skin->SkinArrays(mesh, points, normals, impl.Posed, impl.Skinned))
      {
        vtkErrorMacro(<< impl.Errors.Message);
        return 0;
      }
      impl.SkinNormals = normals;
      impl.SkinTime = impl.Skin->GetMTime();
      impl.SkinValid = true;
      this->LastRequestTimes[1] = seconds(t0, Clock::now());
    }
    // The output: the bind mesh's structure and arrays, the blended arrays in place of theirs, then
    // the skinned points and normals (what the two filters in a pipeline give).
    output->ShallowCopy(mesh);
    if (blends)
    {
      vtkBlendShapeFilter::AddBlendedArrays(impl.Blended, output);
    }
    vtkLinearBlendSkinning::AddSkinnedArrays(impl.Skinned, normals, output);
    skeletonOut->ShallowCopy(impl.Posed);
  }
  catch (const animkit::Error& e)
  {
    vtkErrorMacro(<< e.what());
    output->Initialize();
    skeletonOut->Initialize();
    return 0;
  }
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), time);
  skeletonOut->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), time);
  this->LastRequestTimes[2] = seconds(start, Clock::now());
  return 1;
}

void vtkRigAnimation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SkinningMethod: " << this->SkinningMethod << "\n";
  os << indent << "ComputeNormals: " << this->ComputeNormals << "\n";
  os << indent << "FramesPerSecond: " << this->FramesPerSecond << "\n";
}
