/**
 * @class vtkBlendShapeFilter
 * @brief Blendshapes: F = F0 + sum_i w_i (F_i - F0) on a base mesh and its morph targets.
 *
 * The lecture's blendshape formula applied to the points and to every other floating-point point
 * array that the base and all targets share (same name, same number of components): the output is
 * the base mesh (cells, cell data, field data and unshared point arrays unchanged) with blended
 * points and blended shared arrays. Numerics are animkit::BlendShapes (src/core/blendshape).
 *
 * Inputs: port 0, the base mesh F0 (vtkPolyData); port 1, the targets F_i (vtkPolyData, repeatable:
 * one connection per target, in order). Every target must have the base's number of points and the
 * base's cells (same counts and connectivity of verts, lines, polys and strips).
 *
 * Target names: a field-data string array called "Name" on the target (its first value), else the
 * first string array in its field data, else "Target<i>" for the i-th connection.
 *
 * Weights (dimensionless; 0 = base, 1 = full target; any finite value is allowed, negative or above
 * one extrapolate): SetWeight(i, w) by target index, SetWeightByName(name, w) by target name; the
 * later call wins when both address the same target; unset weights are 0. Keyframed weight tracks
 * (AddWeightKey / AddWeightKeyByName) make a target's weight follow pipeline time (seconds) through
 * an animkit::KeyframeTrack; a track overrides the static weight of its target. With tracks the
 * filter advertises TIME_RANGE (the keys' time span, merged with the input's) and stamps
 * DATA_TIME_STEP on the output.
 *
 * ComputeNormals: when on, point normals are recomputed from the blended points (area-weighted
 * over the polygons and strips, animkit::vertex_normals) and stored as the active "Normals" array;
 * when off, a shared normals array is blended linearly like any other array (not renormalised).
 *
 * Bad input (no targets, a target that is not polydata, a point count or cell topology that differs
 * from the base's, a non-finite weight or point value, a name that matches no target) raises
 * vtkErrorMacro with a message naming the target and the numbers, leaves the output empty and
 * returns 0.
 *
 * Deltas are stored in float when the base's and every target's array are float (VTK's usual point
 * type), else in double; see animkit::DeltaPrecision.
 *
 * The computation is ExecuteBlend (base, targets, time -> output), which RequestData calls with its
 * inputs; its step BlendArrays (the blended arrays, without building an output) is what
 * vtkRigAnimation calls directly, without a pipeline, on the filter object it holds (one executive
 * for its blendshapes-then-skinning frame). The output arrays are kept and overwritten in place
 * while nobody else holds them (private/vtkAnimKitKeptArrays.h); the stored deltas (rebuilt when an input
 * or its MTime changes) and the built weight tracks (kept while the filter's MTime is unchanged)
 * live in the filter object either way.
 *
 * Executive: outside ParaView (which installs its own vtkPVCompositeDataPipeline on every proxy)
 * the filter runs under a vtkStreamingDemandDrivenPipeline rather than VTK's default
 * vtkCompositeDataPipeline: its inputs are single data sets, never iterated over composite blocks,
 * and the composite executive's extra per-request work (composite key copies, input iteration
 * checks) was a fifth of the fixed cost of a blendshapes-then-skinning frame.
 */
#ifndef vtkBlendShapeFilter_h
#define vtkBlendShapeFilter_h

#include "AnimKitFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <vector>

class vtkDataArray;
class vtkPoints;

class vtkAlgorithmOutput;
class vtkDataObject;
class vtkPolyData;

class ANIMKITFILTERS_EXPORT vtkBlendShapeFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkBlendShapeFilter* New();
  vtkTypeMacro(vtkBlendShapeFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum WeightInterpolationModes
  {
    STEP = 0,
    LINEAR = 1,
    CATMULL_ROM = 2
  };
  enum WeightExtrapolationModes
  {
    EXTRAPOLATE_CONSTANT = 0,
    EXTRAPOLATE_LINEAR = 1,
    EXTRAPOLATE_CYCLE = 2
  };

  ///@{
  /// Convenience: the base mesh is input port 0, each target one connection on port 1.
  void SetBaseConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetBaseData(vtkDataObject* data) { this->SetInputData(0, data); }
  void AddTargetConnection(vtkAlgorithmOutput* output) { this->AddInputConnection(1, output); }
  void AddTargetData(vtkDataObject* data) { this->AddInputData(1, data); }
  void RemoveAllTargets() { this->SetInputConnection(1, nullptr); }
  int GetNumberOfTargets() { return this->GetNumberOfInputConnections(1); }
  ///@}

  ///@{
  /// Weight w_i (dimensionless) of target `index` (0-based connection order on port 1).
  void SetWeight(int index, double weight);
  /// The weight set by index (0 if none).
  double GetWeight(int index);
  /// Weight of the target whose name is `name` (resolved when the filter runs).
  void SetWeightByName(const char* name, double weight);
  /// Forget every static weight (by index and by name): all weights become 0.
  void RemoveAllWeights();
  /// Forget the weights set by index only / by name only (the ParaView properties' clean commands).
  void RemoveIndexedWeights();
  void RemoveNamedWeights();
  ///@}

  ///@{
  /// Keyframed weight of target `index` (or the target called `name`): key at `time` (seconds) with
  /// value `weight`; keys may be added in any order, a key at an existing time replaces it.
  void AddWeightKey(int index, double time, double weight);
  void AddWeightKeyByName(const char* name, double time, double weight);
  /// AddWeightKey with the target index given as a number (rounded to the nearest integer): the
  /// command of ParaView's "Weight Keys" property, whose values are all doubles.
  void AddWeightKeyTriple(double index, double time, double weight);
  void RemoveWeightTrack(int index);
  void RemoveAllWeightTracks();
  int GetNumberOfWeightTracks();
  ///@}

  ///@{
  /// How weight tracks interpolate between keys (STEP, LINEAR (default), CATMULL_ROM: Catmull-Rom
  /// with non-uniform Hermite tangents) and extrapolate outside the keys (constant (default), linear,
  /// cycle).
  vtkSetClampMacro(WeightInterpolation, int, STEP, CATMULL_ROM);
  vtkGetMacro(WeightInterpolation, int);
  void SetWeightInterpolationToStep() { this->SetWeightInterpolation(STEP); }
  void SetWeightInterpolationToLinear() { this->SetWeightInterpolation(LINEAR); }
  void SetWeightInterpolationToCatmullRom() { this->SetWeightInterpolation(CATMULL_ROM); }
  vtkSetClampMacro(WeightExtrapolation, int, EXTRAPOLATE_CONSTANT, EXTRAPOLATE_CYCLE);
  vtkGetMacro(WeightExtrapolation, int);
  ///@}

  ///@{
  /// Recompute area-weighted point normals from the blended points (default off).
  vtkSetMacro(ComputeNormals, vtkTypeBool);
  vtkGetMacro(ComputeNormals, vtkTypeBool);
  vtkBooleanMacro(ComputeNormals, vtkTypeBool);
  ///@}

  ///@{
  /// After an update: the weights the last run used (tracks evaluated at its time), the target
  /// names it found, and the names of the point arrays it blended (besides the points).
  int GetNumberOfEvaluatedWeights();
  double GetEvaluatedWeight(int index);
  const char* GetTargetName(int index);
  int GetNumberOfBlendedArrays();
  const char* GetBlendedArrayName(int index);
  ///@}

protected:
  vtkBlendShapeFilter();
  ~vtkBlendShapeFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  vtkExecutive* CreateDefaultExecutive() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Blends `base` (F0) and the `numTargets` targets `targets[i]` (F_i; a null entry is a target
  /// that is not polydata) into `output` with the filter's weights, its weight tracks evaluated at
  /// `time` (seconds), its settings and caches, outside the executive: what RequestData computes
  /// from its inputs (no time stamp). Returns 1, or 0 after vtkErrorMacro with the output empty.
  int ExecuteBlend(vtkPolyData* base, vtkPolyData* const* targets, int numTargets, double time, vtkPolyData* output);

  /// What one blend computes: the blended points, the other blended point arrays (named as the
  /// base's) and, with ComputeNormals, the recomputed normals (named "Normals"). The arrays are the
  /// filter's own, overwritten in place by its next blend when nobody else holds them: valid until
  /// then.
  struct BlendedArrays
  {
    vtkPoints* Points = nullptr;
    std::vector<vtkDataArray*> Arrays;
    vtkDataArray* Normals = nullptr;
  };

  /// The arrays ExecuteBlend puts in its output, without building the output: the step of
  /// ExecuteBlend that a caller assembling its own output (vtkRigAnimation) shares. Returns 1, or 0
  /// after vtkErrorMacro with `blended` empty.
  int BlendArrays(vtkPolyData* base, vtkPolyData* const* targets, int numTargets, double time, BlendedArrays& blended);

  /// Puts `blended` into `output` (a copy of the base's structure and arrays): the points, the
  /// blended arrays in place of the base's, the normals in place of the base's normals.
  static void AddBlendedArrays(const BlendedArrays& blended, vtkPolyData* output);

  int WeightInterpolation = LINEAR;
  int WeightExtrapolation = EXTRAPOLATE_CONSTANT;
  vtkTypeBool ComputeNormals = 0;

private:
  friend class vtkRigAnimation;

  vtkBlendShapeFilter(const vtkBlendShapeFilter&) = delete;
  void operator=(const vtkBlendShapeFilter&) = delete;

  struct Internals;
  Internals* Impl;
};

#endif
