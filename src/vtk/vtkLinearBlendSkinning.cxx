#include "vtkLinearBlendSkinning.h"

#include <algorithm>
#include <string>
#include <type_traits>
#include <vector>

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "private/vtkAnimKitKeptArrays.h"
#include "private/vtkAnimKitSkeletonIO.h"
#include "skinning/dual_quaternion_skinning.h"
#include "skinning/linear_blend_skinning.h"
#include "skinning/packed_skin_weights.h"

vtkStandardNewMacro(vtkLinearBlendSkinning);

namespace
{

// Identity of the weight arrays a cached SkinWeights was read from.
struct WeightKey
{
  vtkAbstractArray* indices = nullptr;
  vtkMTimeType indicesTime = 0;
  vtkAbstractArray* weights = nullptr;
  vtkMTimeType weightsTime = 0;
  vtkMTimeType pointDataTime = 0;
  vtkIdType points = -1;
  // The version of the skeleton's joint names (a new version each time they change), so that a
  // frame does not copy and compare them.
  unsigned long joints = 0;
  bool strict = false;
  int maxInfluences = 0;

  bool operator==(const WeightKey& o) const
  {
    return indices == o.indices && indicesTime == o.indicesTime && weights == o.weights &&
      weightsTime == o.weightsTime && pointDataTime == o.pointDataTime && points == o.points &&
      joints == o.joints && strict == o.strict && maxInfluences == o.maxInfluences;
  }
};

WeightKey MakeKey(vtkPointSet* mesh, unsigned long jointsVersion, bool strict, int maxInfluences)
{
  WeightKey key;
  vtkPointData* pd = mesh->GetPointData();
  key.indices = pd->GetAbstractArray(animkit::vtkio::kSkinJointIndices);
  key.weights = pd->GetAbstractArray(animkit::vtkio::kSkinWeights);
  key.indicesTime = key.indices ? key.indices->GetMTime() : 0;
  key.weightsTime = key.weights ? key.weights->GetMTime() : 0;
  // The dense form reads arrays named by the joints: any change of the point data counts.
  key.pointDataTime = (key.indices || key.weights) ? 0 : pd->GetMTime();
  key.points = mesh->GetNumberOfPoints();
  key.joints = jointsVersion;
  key.strict = strict;
  key.maxInfluences = maxInfluences;
  return key;
}

// Sorted union of the TIME_STEPS of the inputs and the union of their TIME_RANGE.
void MergeTime(vtkInformationVector** inputVector, int ports, vtkInformation* outInfo)
{
  std::vector<double> steps;
  double range[2] = { 0.0, 0.0 };
  bool hasRange = false;
  for (int port = 0; port < ports; ++port)
  {
    vtkInformation* in = inputVector[port]->GetInformationObject(0);
    if (!in)
    {
      continue;
    }
    if (in->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
    {
      const int n = in->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
      const double* t = in->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
      steps.insert(steps.end(), t, t + n);
    }
    if (in->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()))
    {
      const double* r = in->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
      range[0] = hasRange ? std::min(range[0], r[0]) : r[0];
      range[1] = hasRange ? std::max(range[1], r[1]) : r[1];
      hasRange = true;
    }
  }
  outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  if (!steps.empty())
  {
    std::sort(steps.begin(), steps.end());
    steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
    outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), static_cast<int>(steps.size()));
  }
  if (hasRange)
  {
    outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  }
}

template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;

template <typename Scalar>
Eigen::Map<const RowMatrix<Scalar>> ConstRows(vtkDataArray* a)
{
  return Eigen::Map<const RowMatrix<Scalar>>(
    static_cast<const Scalar*>(a->GetVoidPointer(0)), a->GetNumberOfTuples(), 3);
}

template <typename Scalar>
Eigen::Map<RowMatrix<Scalar>> Rows(vtkDataArray* a)
{
  return Eigen::Map<RowMatrix<Scalar>>(static_cast<Scalar*>(a->GetVoidPointer(0)), a->GetNumberOfTuples(), 3);
}

// Skins `points` (and `normals`, may be null) of scalar type Scalar into `outPoints` (`outNormals`).
// `packed` (may be null): the weights in the compact layout, used for LBS and DQS of float points
// without normals.
template <typename Scalar>
void Skin(int method, vtkDataArray* points, vtkDataArray* normals, const animkit::SkinWeights& w,
  const animkit::PackedSkinWeights* packed, const animkit::Transforms& m, vtkDataArray* outPoints,
  vtkDataArray* outNormals)
{
  const auto p = ConstRows<Scalar>(points);
  auto q = Rows<Scalar>(outPoints);
  if (normals)
  {
    const auto n = ConstRows<Scalar>(normals);
    auto qn = Rows<Scalar>(outNormals);
    if (method == vtkLinearBlendSkinning::DUAL_QUATERNION)
    {
      animkit::dual_quaternion_skinning(p, n, w.indices, w.weights, m, q, qn);
    }
    else
    {
      animkit::linear_blend_skinning(p, n, w.indices, w.weights, m, q, qn);
    }
  }
  else if (packed)
  {
    if (method != vtkLinearBlendSkinning::DUAL_QUATERNION)
      animkit::linear_blend_skinning(p, *packed, m, q);
    else if constexpr (std::is_same_v<Scalar, float>)
      animkit::dual_quaternion_skinning(p, *packed, m, q);
    else
      animkit::dual_quaternion_skinning(p, w.indices, w.weights, m, q);
  }
  else if (method == vtkLinearBlendSkinning::DUAL_QUATERNION)
  {
    animkit::dual_quaternion_skinning(p, w.indices, w.weights, m, q);
  }
  else
  {
    animkit::linear_blend_skinning(p, w.indices, w.weights, m, q);
  }
}

} // namespace

struct vtkLinearBlendSkinning::Internals
{
  WeightKey Key;
  bool HasWeights = false;
  animkit::SkinWeights Weights;
  animkit::WeightCheckReport Report;
  animkit::vtkio::WeightSource Source = animkit::vtkio::WeightSource::Sparse;
  // Weights packed for the float-point LBS kernel (uint16 indices, float weights), built from
  // Weights on first use after each weight change.
  bool HasPacked = false;
  animkit::PackedSkinWeights Packed;
  // The skeleton and the bone matrices M it gives, kept while the skeleton input is the same
  // object with the same MTime (a mesh-only change, e.g. blendshape weights, reuses them).
  bool HasSkeleton = false;
  vtkPolyData* SkeletonData = nullptr;
  vtkMTimeType SkeletonTime = 0;
  animkit::Skeleton Skeleton;
  std::vector<std::string> JointNames; // those of version JointsVersion
  unsigned long JointsVersion = 0;
  animkit::Transforms Posed;
  animkit::Transforms Bind;
  animkit::Transforms M;
  // The output points and normals kept between executions (see private/vtkAnimKitKeptArrays.h).
  vtkSmartPointer<vtkPoints> OutPoints;
  vtkSmartPointer<vtkDataArray> OutNormals;
  vtkSmartPointer<vtkDataArray> ConvertedNormals;
};

vtkLinearBlendSkinning::vtkLinearBlendSkinning()
  : Impl(new Internals)
{
  this->SetNumberOfInputPorts(2);
}

vtkLinearBlendSkinning::~vtkLinearBlendSkinning()
{
  delete this->Impl;
}

int vtkLinearBlendSkinning::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  }
  else
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  }
  return 1;
}

vtkExecutive* vtkLinearBlendSkinning::CreateDefaultExecutive()
{
  return vtkStreamingDemandDrivenPipeline::New();
}

int vtkLinearBlendSkinning::ExecuteInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  MergeTime(inputVector, 2, outputVector->GetInformationObject(0));
  return 1;
}

int vtkLinearBlendSkinning::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPointSet* output = vtkPointSet::GetData(outInfo);
  vtkPointSet* mesh = vtkPointSet::GetData(inputVector[0], 0);
  if (!this->ExecuteSkinning(mesh, vtkPolyData::GetData(inputVector[1], 0), output))
  {
    return 0;
  }
  // A mesh without points is passed through without a time stamp.
  if (mesh->GetNumberOfPoints() > 0 && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    output->GetInformation()->Set(
      vtkDataObject::DATA_TIME_STEP(), outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
  return 1;
}

int vtkLinearBlendSkinning::ExecuteSkinning(vtkPointSet* mesh, vtkPolyData* skeletonData, vtkPointSet* output)
{
  output->Initialize();
  if (!mesh || !skeletonData)
  {
    this->NumberOfNormalizedVertices = 0;
    vtkErrorMacro(<< (mesh ? "no skeleton on input port 1" : "no mesh on input port 0"));
    return 0;
  }
  vtkDataArray* normals = this->TransformNormals ? mesh->GetPointData()->GetNormals() : nullptr;
  SkinnedArrays skinned;
  if (!this->SkinArrays(mesh, mesh->GetPoints() ? mesh->GetPoints()->GetData() : nullptr, normals, skeletonData, skinned))
  {
    return 0;
  }
  output->ShallowCopy(mesh);
  AddSkinnedArrays(skinned, normals, output);
  return 1;
}

void vtkLinearBlendSkinning::AddSkinnedArrays(const SkinnedArrays& skinned, vtkDataArray* normals, vtkPointSet* output)
{
  if (skinned.Points)
  {
    output->SetPoints(skinned.Points);
  }
  if (skinned.Normals)
  {
    vtkPointData* opd = output->GetPointData();
    if (normals && normals->GetName())
    {
      opd->RemoveArray(normals->GetName());
    }
    opd->SetNormals(skinned.Normals);
  }
}

int vtkLinearBlendSkinning::SkinArrays(
  vtkPointSet* mesh, vtkDataArray* inPoints, vtkDataArray* inNormals, vtkPolyData* skeletonData, SkinnedArrays& result)
{
  result = SkinnedArrays();
  this->NumberOfNormalizedVertices = 0;
  if (!mesh || !skeletonData)
  {
    vtkErrorMacro(<< (mesh ? "no skeleton on input port 1" : "no mesh on input port 0"));
    return 0;
  }
  try
  {
    Internals& impl = *this->Impl;
    const bool skeletonChanged = !impl.HasSkeleton || impl.SkeletonData != skeletonData ||
      impl.SkeletonTime != skeletonData->GetMTime();
    if (skeletonChanged)
    {
      impl.HasSkeleton = false;
      impl.Skeleton = animkit::vtkio::SkeletonFromPolyData(skeletonData);
      if (impl.JointsVersion == 0 || impl.Skeleton.joint_names != impl.JointNames)
      {
        impl.JointNames = impl.Skeleton.joint_names;
        ++impl.JointsVersion;
      }
    }
    const animkit::Skeleton& skeleton = impl.Skeleton;
    const vtkIdType n = mesh->GetNumberOfPoints();
    const WeightKey key = MakeKey(mesh, impl.JointsVersion, this->StrictWeights != 0, this->MaximumInfluences);
    if (!impl.HasWeights || !(key == impl.Key))
    {
      impl.HasWeights = false;
      impl.Weights = animkit::vtkio::ReadSkinWeights(mesh, skeleton, this->MaximumInfluences,
        this->StrictWeights ? animkit::WeightPolicy::Strict : animkit::WeightPolicy::Normalize, &impl.Source,
        &impl.Report);
      impl.Key = key;
      impl.HasWeights = true;
      impl.HasPacked = false;
    }
    this->NumberOfNormalizedVertices = impl.Report.normalized_vertices;
    this->DenseWeightsConverted = impl.Source == animkit::vtkio::WeightSource::Dense;

    if (skeletonChanged)
    {
      skeleton.world_transforms(skeleton.bind_pose(), impl.Bind);
      if (animkit::vtkio::HasWorldTransforms(skeletonData))
      {
        impl.Posed = animkit::vtkio::WorldTransformsFromPolyData(skeletonData, skeleton.joint_count());
      }
      else
      {
        skeleton.world_transforms(animkit::vtkio::PoseFromPolyData(skeletonData, skeleton), impl.Posed);
      }
      impl.M = animkit::skinning_transforms(impl.Posed, impl.Bind);
      impl.SkeletonData = skeletonData;
      impl.SkeletonTime = skeletonData->GetMTime();
      impl.HasSkeleton = true;
    }

    if (n == 0 || !inPoints)
    {
      return 1;
    }
    if (inPoints->GetNumberOfComponents() != 3 || inPoints->GetNumberOfTuples() != n)
    {
      animkit::fail("points to skin: ", inPoints->GetNumberOfTuples(), " tuples of ", inPoints->GetNumberOfComponents(),
        " components, expected ", n, " of 3");
    }
    vtkSmartPointer<vtkDataArray> points = inPoints;
    if (inPoints->GetDataType() != VTK_FLOAT && inPoints->GetDataType() != VTK_DOUBLE)
    {
      auto converted = vtkSmartPointer<vtkDoubleArray>::New();
      converted->DeepCopy(inPoints);
      points = converted;
    }
    // The skinned points (and normals) overwrite the kept ones of the previous execution when
    // nobody else holds them (no allocation per frame).
    vtkPoints* outPoints =
      vtkAnimKitKeptArrays::WritablePoints(impl.OutPoints, points->GetDataType(), inPoints->GetName(), n);
    vtkDataArray* outPointData = outPoints->GetData();

    vtkSmartPointer<vtkDataArray> normals;
    vtkDataArray* outNormals = nullptr;
    if (inNormals && inNormals->GetNumberOfComponents() == 3 && inNormals->GetNumberOfTuples() == n)
    {
      normals = inNormals;
      if (inNormals->GetDataType() != points->GetDataType())
      {
        normals.TakeReference(points->NewInstance());
        normals->DeepCopy(inNormals);
      }
      outNormals = vtkAnimKitKeptArrays::Writable(impl.OutNormals, points->GetDataType(), inNormals->GetName(), 3, n);
    }
    else if (inNormals)
    {
      animkit::fail("point normals '", inNormals->GetName() ? inNormals->GetName() : "",
        "' must have 3 components and one tuple per point");
    }

    if (points->GetDataType() == VTK_FLOAT)
    {
      // Float points: LBS and DQS without normals read the packed weights (half the bytes; the
      // float rounding of the weights is below that of the output, see
      // skinning/packed_skin_weights.h).
      const bool usePacked = !normals;
      if (usePacked && !impl.HasPacked)
      {
        animkit::pack_skin_weights(impl.Weights, skeleton.joint_count(), impl.Packed);
        impl.HasPacked = true;
      }
      Skin<float>(this->Method, points, normals, impl.Weights, usePacked ? &impl.Packed : nullptr, impl.M,
        outPointData, outNormals);
    }
    else
    {
      Skin<double>(this->Method, points, normals, impl.Weights, nullptr, impl.M, outPointData, outNormals);
    }

    result.Points = outPoints;
    if (outNormals)
    {
      result.Normals = outNormals;
      if (inNormals->GetDataType() != outNormals->GetDataType())
      {
        // Normals of another type than the points: skinned in the points' type, returned in theirs.
        impl.ConvertedNormals.TakeReference(inNormals->NewInstance());
        impl.ConvertedNormals->DeepCopy(outNormals);
        impl.ConvertedNormals->SetName(inNormals->GetName());
        result.Normals = impl.ConvertedNormals;
      }
    }
  }
  catch (const animkit::Error& e)
  {
    vtkErrorMacro(<< e.what());
    result = SkinnedArrays();
    return 0;
  }
  return 1;
}

void vtkLinearBlendSkinning::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << (this->Method == LINEAR ? "Linear" : "DualQuaternion") << "\n";
  os << indent << "TransformNormals: " << this->TransformNormals << "\n";
  os << indent << "StrictWeights: " << this->StrictWeights << "\n";
  os << indent << "MaximumInfluences: " << this->MaximumInfluences << "\n";
}
