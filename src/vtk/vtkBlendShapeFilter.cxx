#include "vtkBlendShapeFilter.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "blendshape/blend_shapes.h"
#include "blendshape/vertex_normals.h"
#include "common/error.h"
#include "keyframe/track.h"
#include "private/vtkAnimKitKeptArrays.h"

vtkStandardNewMacro(vtkBlendShapeFilter);

namespace
{

/// A static weight: by target index, or by target name when ByName.
struct WeightAssignment
{
  bool ByName = false;
  int Index = -1;
  std::string Name;
  double Weight = 0.0;
};

/// The keys of one weight track, addressed by target index, or by target name when ByName.
struct WeightTrack
{
  bool ByName = false;
  int Index = -1;
  std::string Name;
  std::map<double, double> Keys; // time (s) -> weight
};

/// One blended array: the points (Name empty) or a shared point-data array.
struct BlendedArray
{
  std::string Name;
  int DataType = VTK_FLOAT;
  int Components = 3;
  std::unique_ptr<animkit::BlendShapes> Blend;
  // The output array kept between executions (see private/vtkAnimKitKeptArrays.h); for the
  // points (array 0) the kept vtkPoints.
  vtkSmartPointer<vtkDataArray> Kept;
  vtkSmartPointer<vtkPoints> KeptPoints;
};

std::string Quote(const std::string& s)
{
  return "\"" + s + "\"";
}

/// Calls f with the flat values of `array` (tuple-major, as VTK stores them): a zero-copy map for
/// float and double arrays, a double copy for anything else.
template <typename F>
void WithFlatValues(vtkDataArray* array, F&& f)
{
  const Eigen::Index n = static_cast<Eigen::Index>(array->GetNumberOfValues());
  if (auto* d = vtkDoubleArray::SafeDownCast(array))
  {
    f(Eigen::Map<const Eigen::VectorXd>(d->GetPointer(0), n));
  }
  else if (auto* s = vtkFloatArray::SafeDownCast(array))
  {
    f(Eigen::Map<const Eigen::VectorXf>(s->GetPointer(0), n));
  }
  else
  {
    Eigen::VectorXd copy(n);
    const int nc = array->GetNumberOfComponents();
    for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < nc; ++c)
      {
        copy[i * nc + c] = array->GetComponent(i, c);
      }
    }
    f(copy);
  }
}

/// Empty when `a` (a target's cells) equals `b` (the base's); otherwise what differs.
std::string CompareCells(vtkCellArray* target, vtkCellArray* base, const char* kind)
{
  const vtkIdType nt = target ? target->GetNumberOfCells() : 0;
  const vtkIdType nb = base ? base->GetNumberOfCells() : 0;
  std::ostringstream os;
  if (nt != nb)
  {
    os << "has " << nt << " " << kind << ", the base has " << nb;
    return os.str();
  }
  if (nb == 0)
  {
    return std::string();
  }
  auto it = vtk::TakeSmartPointer(target->NewIterator());
  auto ib = vtk::TakeSmartPointer(base->NewIterator());
  for (it->GoToFirstCell(), ib->GoToFirstCell(); !ib->IsDoneWithTraversal();
       it->GoToNextCell(), ib->GoToNextCell())
  {
    vtkIdType st, sb;
    const vtkIdType *pt, *pb;
    it->GetCurrentCell(st, pt);
    ib->GetCurrentCell(sb, pb);
    if (st != sb || !std::equal(pt, pt + st, pb))
    {
      os << kind << " cell " << ib->GetCurrentCellId() << " has vertices (";
      for (vtkIdType k = 0; k < st; ++k)
        os << (k ? " " : "") << pt[k];
      os << "), the base's has (";
      for (vtkIdType k = 0; k < sb; ++k)
        os << (k ? " " : "") << pb[k];
      os << ")";
      return os.str();
    }
  }
  return std::string();
}

/// Name of a target: field-data string array "Name", else the first field-data string array, else
/// "Target<index>".
std::string TargetName(vtkDataObject* target, int index)
{
  vtkFieldData* fd = target->GetFieldData();
  vtkStringArray* names = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray("Name")) : nullptr;
  for (int a = 0; fd && !names && a < fd->GetNumberOfArrays(); ++a)
  {
    names = vtkStringArray::SafeDownCast(fd->GetAbstractArray(a));
  }
  if (names && names->GetNumberOfValues() > 0 && !names->GetValue(0).empty())
  {
    return names->GetValue(0);
  }
  return "Target" + std::to_string(index);
}

/// Triangles of the polygons (fans) and strips of `mesh`, for normals.
animkit::Triangles MeshTriangles(vtkPolyData* mesh)
{
  std::vector<int> tri;
  vtkIdType size;
  const vtkIdType* ids;
  if (vtkCellArray* polys = mesh->GetPolys())
  {
    auto it = vtk::TakeSmartPointer(polys->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      it->GetCurrentCell(size, ids);
      for (vtkIdType k = 1; k + 1 < size; ++k)
      {
        tri.insert(tri.end(), { static_cast<int>(ids[0]), static_cast<int>(ids[k]), static_cast<int>(ids[k + 1]) });
      }
    }
  }
  if (vtkCellArray* strips = mesh->GetStrips())
  {
    auto it = vtk::TakeSmartPointer(strips->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      it->GetCurrentCell(size, ids);
      for (vtkIdType k = 0; k + 2 < size; ++k)
      {
        // Every other triangle of a strip is flipped to keep one orientation.
        const bool even = (k % 2) == 0;
        tri.insert(tri.end(), { static_cast<int>(ids[k]), static_cast<int>(ids[even ? k + 1 : k + 2]),
                                static_cast<int>(ids[even ? k + 2 : k + 1]) });
      }
    }
  }
  animkit::Triangles out(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (Eigen::Index f = 0; f < out.rows(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      out(f, k) = tri[static_cast<std::size_t>(3 * f + k)];
    }
  }
  return out;
}

animkit::Interpolation ToInterpolation(int mode)
{
  switch (mode)
  {
    case vtkBlendShapeFilter::STEP:
      return animkit::Interpolation::Constant;
    case vtkBlendShapeFilter::CATMULL_ROM:
      return animkit::Interpolation::CatmullRom;
    default:
      return animkit::Interpolation::Linear;
  }
}

animkit::Extrapolation ToExtrapolation(int mode)
{
  switch (mode)
  {
    case vtkBlendShapeFilter::EXTRAPOLATE_LINEAR:
      return animkit::Extrapolation::Linear;
    case vtkBlendShapeFilter::EXTRAPOLATE_CYCLE:
      return animkit::Extrapolation::Cycle;
    default:
      return animkit::Extrapolation::Constant;
  }
}

} // namespace

struct vtkBlendShapeFilter::Internals
{
  std::vector<WeightAssignment> Weights;
  std::vector<WeightTrack> Tracks;
  // Tracks as animkit::KeyframeTrack (one entry per Tracks entry, null until built), built at the
  // filter's MTime BuiltTracksTime.
  std::vector<std::unique_ptr<animkit::KeyframeTrack>> BuiltTracks;
  vtkMTimeType BuiltTracksTime = 0;

  // Built from the inputs; rebuilt when an input or its modification time changes.
  std::vector<std::pair<vtkDataObject*, vtkMTimeType>> CacheKey;
  std::vector<BlendedArray> Arrays; // [0] is the points
  std::vector<std::string> Names;
  animkit::Triangles Triangles;
  bool TrianglesReady = false;
  bool CachedComputeNormals = false;

  std::vector<double> Evaluated;
  Eigen::VectorXd PointScratch, NormalScratch;
  vtkSmartPointer<vtkDataArray> KeptNormals;

  void ClearCache()
  {
    this->CacheKey.clear();
    this->Arrays.clear();
    this->Names.clear();
    this->TrianglesReady = false;
  }

  /// The index of the target called `name`, or -1.
  int Find(const std::string& name) const
  {
    auto it = std::find(this->Names.begin(), this->Names.end(), name);
    return it == this->Names.end() ? -1 : static_cast<int>(it - this->Names.begin());
  }

  std::string KnownNames() const
  {
    std::ostringstream os;
    for (std::size_t i = 0; i < this->Names.size(); ++i)
      os << (i ? ", " : "") << Quote(this->Names[i]);
    return os.str();
  }

  std::string Describe(int index) const
  {
    return std::to_string(index) + " (" + Quote(this->Names[static_cast<std::size_t>(index)]) + ")";
  }

  bool HasTracks() const
  {
    for (const auto& t : this->Tracks)
      if (!t.Keys.empty())
        return true;
    return false;
  }

  WeightTrack& TrackFor(bool byName, int index, const std::string& name)
  {
    for (auto& t : this->Tracks)
    {
      if (t.ByName == byName && (byName ? t.Name == name : t.Index == index))
        return t;
    }
    this->Tracks.push_back(WeightTrack{ byName, byName ? -1 : index, name, {} });
    return this->Tracks.back();
  }
};

vtkBlendShapeFilter::vtkBlendShapeFilter()
  : Impl(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

vtkBlendShapeFilter::~vtkBlendShapeFilter()
{
  delete this->Impl;
}

int vtkBlendShapeFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

void vtkBlendShapeFilter::SetWeight(int index, double weight)
{
  auto& w = this->Impl->Weights;
  w.erase(std::remove_if(w.begin(), w.end(),
            [&](const WeightAssignment& a) { return !a.ByName && a.Index == index; }),
    w.end());
  w.push_back(WeightAssignment{ false, index, std::string(), weight });
  this->Modified();
}

double vtkBlendShapeFilter::GetWeight(int index)
{
  for (const auto& a : this->Impl->Weights)
  {
    if (!a.ByName && a.Index == index)
      return a.Weight;
  }
  return 0.0;
}

void vtkBlendShapeFilter::SetWeightByName(const char* name, double weight)
{
  const std::string key = name ? name : "";
  auto& w = this->Impl->Weights;
  w.erase(std::remove_if(w.begin(), w.end(),
            [&](const WeightAssignment& a) { return a.ByName && a.Name == key; }),
    w.end());
  w.push_back(WeightAssignment{ true, -1, key, weight });
  this->Modified();
}

void vtkBlendShapeFilter::RemoveAllWeights()
{
  if (!this->Impl->Weights.empty())
  {
    this->Impl->Weights.clear();
    this->Modified();
  }
}

void vtkBlendShapeFilter::RemoveIndexedWeights()
{
  auto& w = this->Impl->Weights;
  w.erase(std::remove_if(w.begin(), w.end(), [](const WeightAssignment& a) { return !a.ByName; }), w.end());
  this->Modified();
}

void vtkBlendShapeFilter::RemoveNamedWeights()
{
  auto& w = this->Impl->Weights;
  w.erase(std::remove_if(w.begin(), w.end(), [](const WeightAssignment& a) { return a.ByName; }), w.end());
  this->Modified();
}

void vtkBlendShapeFilter::AddWeightKey(int index, double time, double weight)
{
  this->Impl->TrackFor(false, index, std::string()).Keys[time] = weight;
  this->Modified();
}

void vtkBlendShapeFilter::AddWeightKeyTriple(double index, double time, double weight)
{
  const double rounded = std::isfinite(index) ? std::round(index) : -1.0;
  this->AddWeightKey(rounded >= 0.0 && rounded < 1e9 ? static_cast<int>(rounded) : -1, time, weight);
}

void vtkBlendShapeFilter::AddWeightKeyByName(const char* name, double time, double weight)
{
  this->Impl->TrackFor(true, -1, name ? name : "").Keys[time] = weight;
  this->Modified();
}

void vtkBlendShapeFilter::RemoveWeightTrack(int index)
{
  auto& t = this->Impl->Tracks;
  t.erase(std::remove_if(t.begin(), t.end(),
            [&](const WeightTrack& k) { return !k.ByName && k.Index == index; }),
    t.end());
  this->Modified();
}

void vtkBlendShapeFilter::RemoveAllWeightTracks()
{
  if (!this->Impl->Tracks.empty())
  {
    this->Impl->Tracks.clear();
    this->Modified();
  }
}

int vtkBlendShapeFilter::GetNumberOfWeightTracks()
{
  return static_cast<int>(this->Impl->Tracks.size());
}

int vtkBlendShapeFilter::GetNumberOfEvaluatedWeights()
{
  return static_cast<int>(this->Impl->Evaluated.size());
}

double vtkBlendShapeFilter::GetEvaluatedWeight(int index)
{
  const auto& e = this->Impl->Evaluated;
  return (index >= 0 && index < static_cast<int>(e.size())) ? e[static_cast<std::size_t>(index)] : 0.0;
}

const char* vtkBlendShapeFilter::GetTargetName(int index)
{
  const auto& n = this->Impl->Names;
  return (index >= 0 && index < static_cast<int>(n.size())) ? n[static_cast<std::size_t>(index)].c_str()
                                                            : nullptr;
}

int vtkBlendShapeFilter::GetNumberOfBlendedArrays()
{
  return this->Impl->Arrays.empty() ? 0 : static_cast<int>(this->Impl->Arrays.size()) - 1;
}

const char* vtkBlendShapeFilter::GetBlendedArrayName(int index)
{
  const auto& a = this->Impl->Arrays;
  return (index >= 0 && index + 1 < static_cast<int>(a.size()))
    ? a[static_cast<std::size_t>(index + 1)].Name.c_str()
    : nullptr;
}

vtkExecutive* vtkBlendShapeFilter::CreateDefaultExecutive()
{
  return vtkStreamingDemandDrivenPipeline::New();
}

int vtkBlendShapeFilter::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Impl->HasTracks())
  {
    return 1;
  }
  double range[2] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MIN };
  for (const auto& t : this->Impl->Tracks)
  {
    if (!t.Keys.empty())
    {
      range[0] = std::min(range[0], t.Keys.begin()->first);
      range[1] = std::max(range[1], t.Keys.rbegin()->first);
    }
  }
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()))
  {
    const double* in = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    range[0] = std::min(range[0], in[0]);
    range[1] = std::max(range[1], in[1]);
  }
  outputVector->GetInformationObject(0)->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkBlendShapeFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  vtkPolyData* base = vtkPolyData::GetData(inputVector[0], 0);
  const int numTargets = inputVector[1]->GetNumberOfInformationObjects();
  std::vector<vtkPolyData*> targets(static_cast<std::size_t>(numTargets));
  for (int i = 0; i < numTargets; ++i)
  {
    targets[static_cast<std::size_t>(i)] = vtkPolyData::GetData(inputVector[1], i);
  }
  double time = 0.0;
  const bool hasTracks = this->Impl->HasTracks();
  const bool hasTime = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()) != 0;
  if (hasTime)
  {
    time = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  else if (hasTracks && outInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()))
  {
    time = outInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE())[0];
  }
  if (!this->ExecuteBlend(base, targets.data(), numTargets, time, output))
  {
    return 0;
  }
  if (hasTracks || hasTime)
  {
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), time);
  }
  return 1;
}

int vtkBlendShapeFilter::ExecuteBlend(
  vtkPolyData* base, vtkPolyData* const* targets, int numTargets, double time, vtkPolyData* output)
{
  output->Initialize();
  BlendedArrays blended;
  if (!this->BlendArrays(base, targets, numTargets, time, blended))
  {
    return 0;
  }
  // The output: the base's structure and arrays, the blended ones in place of theirs.
  output->CopyStructure(base);
  output->GetPointData()->PassData(base->GetPointData());
  output->GetCellData()->PassData(base->GetCellData());
  output->GetFieldData()->PassData(base->GetFieldData());
  AddBlendedArrays(blended, output);
  return 1;
}

void vtkBlendShapeFilter::AddBlendedArrays(const BlendedArrays& blended, vtkPolyData* output)
{
  output->SetPoints(blended.Points);
  vtkPointData* pd = output->GetPointData();
  for (vtkDataArray* a : blended.Arrays)
  {
    pd->AddArray(a);
  }
  if (blended.Normals)
  {
    if (vtkDataArray* old = pd->GetNormals())
    {
      pd->RemoveArray(old->GetName());
    }
    pd->RemoveArray("Normals");
    pd->SetNormals(blended.Normals);
  }
}

int vtkBlendShapeFilter::BlendArrays(
  vtkPolyData* base, vtkPolyData* const* inputTargets, int numTargets, double time, BlendedArrays& result)
{
  Internals& impl = *this->Impl;
  impl.Evaluated.clear();
  result = BlendedArrays();

  auto failWith = [&](const std::string& message) {
    vtkErrorMacro(<< message);
    result = BlendedArrays();
    return 0;
  };

  if (!base)
  {
    return failWith("no base mesh: connect a vtkPolyData to input port 0");
  }
  if (numTargets == 0)
  {
    impl.ClearCache();
    return failWith("no targets: connect at least one target mesh to input port 1");
  }
  std::vector<vtkPolyData*> targets(static_cast<std::size_t>(numTargets));
  std::vector<std::pair<vtkDataObject*, vtkMTimeType>> key{ { base, base->GetMTime() } };
  for (int i = 0; i < numTargets; ++i)
  {
    targets[static_cast<std::size_t>(i)] = inputTargets[i];
    if (!targets[static_cast<std::size_t>(i)])
    {
      impl.ClearCache();
      return failWith("target " + std::to_string(i) + " is not a vtkPolyData");
    }
    key.emplace_back(targets[static_cast<std::size_t>(i)], targets[static_cast<std::size_t>(i)]->GetMTime());
  }

  try
  {
    // (Re)build the stored deltas when an input changed.
    if (key != impl.CacheKey || impl.CachedComputeNormals != (this->ComputeNormals != 0))
    {
      impl.ClearCache();
      std::vector<std::string> names;
      for (int i = 0; i < numTargets; ++i)
      {
        names.push_back(TargetName(targets[static_cast<std::size_t>(i)], i));
      }
      impl.Names = names;
      const vtkIdType np = base->GetNumberOfPoints();
      for (int i = 0; i < numTargets; ++i)
      {
        vtkPolyData* t = targets[static_cast<std::size_t>(i)];
        if (t->GetNumberOfPoints() != np)
        {
          std::ostringstream os;
          os << "point count mismatch: target " << impl.Describe(i) << " has " << t->GetNumberOfPoints()
             << " points, the base has " << np;
          impl.ClearCache();
          return failWith(os.str());
        }
        const std::pair<vtkCellArray*, vtkCellArray*> kinds[] = { { t->GetVerts(), base->GetVerts() },
          { t->GetLines(), base->GetLines() }, { t->GetPolys(), base->GetPolys() },
          { t->GetStrips(), base->GetStrips() } };
        const char* kindNames[] = { "vertex cells", "line cells", "polygons", "triangle strips" };
        for (int k = 0; k < 4; ++k)
        {
          const std::string diff = CompareCells(kinds[k].first, kinds[k].second, kindNames[k]);
          if (!diff.empty())
          {
            impl.ClearCache();
            return failWith("cell topology mismatch: target " + impl.Describe(i) + " " + diff);
          }
        }
      }
      if (np == 0)
      {
        impl.ClearCache();
        return failWith("the base mesh has no points");
      }

      // The points, then each floating-point point array that every target shares.
      std::vector<vtkDataArray*> baseArrays{ base->GetPoints()->GetData() };
      std::vector<std::string> arrayNames{ std::string() };
      vtkPointData* bpd = base->GetPointData();
      for (int a = 0; a < bpd->GetNumberOfArrays(); ++a)
      {
        vtkDataArray* arr = bpd->GetArray(a);
        if (!arr || !arr->GetName() || (arr->GetDataType() != VTK_FLOAT && arr->GetDataType() != VTK_DOUBLE))
          continue;
        if (this->ComputeNormals && arr == bpd->GetNormals())
          continue;
        bool shared = arr->GetNumberOfTuples() == np;
        for (int i = 0; shared && i < numTargets; ++i)
        {
          vtkDataArray* ta = targets[static_cast<std::size_t>(i)]->GetPointData()->GetArray(arr->GetName());
          shared = ta && ta->GetNumberOfComponents() == arr->GetNumberOfComponents() &&
            ta->GetNumberOfTuples() == np;
        }
        if (shared)
        {
          baseArrays.push_back(arr);
          arrayNames.emplace_back(arr->GetName());
        }
      }
      for (std::size_t a = 0; a < baseArrays.size(); ++a)
      {
        vtkDataArray* ba = baseArrays[a];
        auto targetArray = [&](int i) -> vtkDataArray* {
          vtkPolyData* t = targets[static_cast<std::size_t>(i)];
          return a == 0 ? t->GetPoints()->GetData() : t->GetPointData()->GetArray(arrayNames[a].c_str());
        };
        bool allFloat = ba->GetDataType() == VTK_FLOAT;
        for (int i = 0; allFloat && i < numTargets; ++i)
          allFloat = targetArray(i)->GetDataType() == VTK_FLOAT;
        BlendedArray blended;
        blended.Name = arrayNames[a];
        blended.DataType = ba->GetDataType() == VTK_DOUBLE ? VTK_DOUBLE : VTK_FLOAT;
        blended.Components = ba->GetNumberOfComponents();
        const auto precision = allFloat ? animkit::DeltaPrecision::Float : animkit::DeltaPrecision::Double;
        WithFlatValues(ba, [&](const auto& values) {
          blended.Blend =
            std::make_unique<animkit::BlendShapes>(values, blended.Components, numTargets, precision);
        });
        for (int i = 0; i < numTargets; ++i)
        {
          WithFlatValues(targetArray(i), [&](const auto& values) {
            blended.Blend->set_target(i, values, impl.Names[static_cast<std::size_t>(i)]);
          });
        }
        impl.Arrays.push_back(std::move(blended));
      }
      impl.CacheKey = key;
      impl.CachedComputeNormals = this->ComputeNormals != 0;
    }

    // Weights: static assignments in call order, then tracks at the requested time.
    std::vector<double> weights(static_cast<std::size_t>(numTargets), 0.0);
    auto resolve = [&](bool byName, int index, const std::string& name, const char* what) -> int {
      if (!byName)
      {
        if (index < 0 || index >= numTargets)
        {
          animkit::fail(what, " given for target ", index, ", but there are ", numTargets,
            " targets (indices 0 to ", numTargets - 1, ")");
        }
        return index;
      }
      const int found = impl.Find(name);
      if (found < 0)
      {
        animkit::fail(what, " given for target name ", Quote(name),
          ", which no target has (targets: ", impl.KnownNames(), ")");
      }
      return found;
    };
    for (const auto& a : impl.Weights)
    {
      weights[static_cast<std::size_t>(resolve(a.ByName, a.Index, a.Name, "a weight"))] = a.Weight;
    }
    // Every edit of the keys or of the modes is a Modified(): the built tracks are kept while the
    // filter's MTime is unchanged (frames that only change the requested time reuse them).
    if (impl.BuiltTracksTime != this->GetMTime() || impl.BuiltTracks.size() != impl.Tracks.size())
    {
      impl.BuiltTracks.clear();
      impl.BuiltTracks.resize(impl.Tracks.size());
      impl.BuiltTracksTime = this->GetMTime();
    }
    for (std::size_t i = 0; i < impl.Tracks.size(); ++i)
    {
      const WeightTrack& t = impl.Tracks[i];
      if (t.Keys.empty())
        continue;
      const int target = resolve(t.ByName, t.Index, t.Name, "a weight track");
      try
      {
        std::unique_ptr<animkit::KeyframeTrack>& track = impl.BuiltTracks[i];
        if (!track)
        {
          Eigen::VectorXd times(static_cast<Eigen::Index>(t.Keys.size()));
          Eigen::MatrixXd values(times.size(), 1);
          Eigen::Index k = 0;
          for (const auto& kv : t.Keys)
          {
            times[k] = kv.first;
            values(k, 0) = kv.second;
            ++k;
          }
          auto built = std::make_unique<animkit::KeyframeTrack>(times, values, ToInterpolation(this->WeightInterpolation));
          built->set_extrapolation(ToExtrapolation(this->WeightExtrapolation), ToExtrapolation(this->WeightExtrapolation));
          track = std::move(built);
        }
        weights[static_cast<std::size_t>(target)] = track->evaluate_scalar(time);
      }
      catch (const animkit::Error& e)
      {
        animkit::fail("weight track of target ", impl.Describe(target), ": ", e.what());
      }
    }
    const Eigen::Map<const Eigen::VectorXd> w(weights.data(), numTargets);
    impl.Arrays[0].Blend->check_weights(w);

    // The blended arrays overwrite the kept ones of the previous evaluation when nobody else
    // holds them (no allocation per frame).
    vtkDataArray* blendedPoints = nullptr;
    for (std::size_t a = 0; a < impl.Arrays.size(); ++a)
    {
      BlendedArray& ba = impl.Arrays[a];
      const vtkIdType n = static_cast<vtkIdType>(ba.Blend->size());
      vtkDataArray* out = nullptr;
      if (a == 0)
      {
        result.Points = vtkAnimKitKeptArrays::WritablePoints(
          ba.KeptPoints, ba.DataType, base->GetPoints()->GetData()->GetName(), n / ba.Components);
        out = result.Points->GetData();
        blendedPoints = out;
      }
      else
      {
        out = vtkAnimKitKeptArrays::Writable(ba.Kept, ba.DataType, ba.Name.c_str(), ba.Components, n / ba.Components);
        result.Arrays.push_back(out);
      }
      if (ba.DataType == VTK_DOUBLE)
      {
        ba.Blend->evaluate(w, Eigen::Map<Eigen::VectorXd>(static_cast<double*>(out->GetVoidPointer(0)), n));
      }
      else
      {
        ba.Blend->evaluate(w, Eigen::Map<Eigen::VectorXf>(static_cast<float*>(out->GetVoidPointer(0)), n));
      }
    }

    if (this->ComputeNormals)
    {
      if (!impl.TrianglesReady)
      {
        impl.Triangles = MeshTriangles(base);
        impl.TrianglesReady = true;
      }
      const Eigen::Index n = static_cast<Eigen::Index>(blendedPoints->GetNumberOfValues());
      impl.PointScratch.resize(n);
      impl.NormalScratch.resize(n);
      WithFlatValues(blendedPoints, [&](const auto& values) { impl.PointScratch = values.template cast<double>(); });
      animkit::vertex_normals(impl.PointScratch, impl.Triangles, impl.NormalScratch);
      vtkDataArray* normals = vtkAnimKitKeptArrays::Writable(
        impl.KeptNormals, blendedPoints->GetDataType(), "Normals", 3, n / 3);
      if (normals->GetDataType() == VTK_DOUBLE)
      {
        Eigen::Map<Eigen::VectorXd>(static_cast<double*>(normals->GetVoidPointer(0)), n) = impl.NormalScratch;
      }
      else
      {
        Eigen::Map<Eigen::VectorXf>(static_cast<float*>(normals->GetVoidPointer(0)), n) = impl.NormalScratch.cast<float>();
      }
      result.Normals = normals;
    }

    impl.Evaluated = weights;
  }
  catch (const animkit::Error& e)
  {
    // A failed build leaves no cache behind (bad weights keep the built one).
    if (impl.CacheKey != key)
    {
      impl.ClearCache();
    }
    return failWith(e.what());
  }
  return 1;
}

void vtkBlendShapeFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfTargets: " << this->GetNumberOfInputConnections(1) << "\n";
  os << indent << "Weights:";
  for (const auto& a : this->Impl->Weights)
  {
    os << " " << (a.ByName ? Quote(a.Name) : std::to_string(a.Index)) << "=" << a.Weight;
  }
  os << "\n";
  os << indent << "NumberOfWeightTracks: " << this->Impl->Tracks.size() << "\n";
  os << indent << "WeightInterpolation: " << this->WeightInterpolation << "\n";
  os << indent << "WeightExtrapolation: " << this->WeightExtrapolation << "\n";
  os << indent << "ComputeNormals: " << (this->ComputeNormals ? "On" : "Off") << "\n";
}
