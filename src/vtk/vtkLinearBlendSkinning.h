/**
 * @class vtkLinearBlendSkinning
 * @brief Skins a bind mesh by a posed skeleton: linear blend (LBS) or dual-quaternion (DQS).
 *
 * The lecture's linear blend skinning q_i = sum_j w_ij M_j p_i with the bone matrices
 * M_j = WorldTransform_j(pose) * WorldTransform_j(bind)^-1, or dual-quaternion skinning (Kavan,
 * Collins, Zara and O'Sullivan 2008) with the same M_j. Numerics are in src/core/skinning
 * (animkit::linear_blend_skinning, animkit::dual_quaternion_skinning).
 *
 * Inputs:
 *  - port 0: the bind mesh (any vtkPointSet), points in metres, with the weights as point data:
 *    SkinJointIndices (k ints) and SkinWeights (k doubles), or the dense form (one 1-component
 *    array per joint, named by the joint; the MaximumInfluences largest are kept);
 *  - port 1: the posed skeleton (vtkPolyData of src/vtk/private/vtkAnimKitSkeletonIO.h). The bind
 *    world transforms come from BindLocalRotation/BindLocalTranslation by forward kinematics; the
 *    posed ones from the WorldTransform array when present, else by forward kinematics of
 *    LocalRotation/LocalTranslation.
 *
 * Output: the mesh (cells and other arrays unchanged) with skinned points (same precision as the
 * input's) and, when TransformNormals is on and the mesh has point normals, transformed normals
 * (LBS: cofactor of the blended linear part; DQS: the blended rotation).
 *
 * Weights are checked once per change of the weight arrays: a negative weight, an unknown joint
 * index or a wrong array size is an error naming the array and the vertex; rows not summing to one
 * are renormalized, or rejected when StrictWeights is on. The skeleton and its bone matrices are
 * kept while the skeleton input's MTime is unchanged (a mesh-only change re-skins with them).
 *
 * Precision: double points are skinned in double with double weights. Float points without normals
 * (LBS and DQS) go through animkit::PackedSkinWeights (uint16 indices, float weights, float arithmetic:
 * errors of a few float roundings of the result, see skinning/packed_skin_weights.h), the rest in
 * double with the result rounded to float.
 *
 * Time: the filter advertises the union of its inputs' TIME_STEPS and TIME_RANGE (so a keyframed
 * or motion-captured skeleton animates the mesh), passes the requested time upstream and stamps
 * DATA_TIME_STEP on the output.
 *
 * Errors (vtkErrorMacro, empty output, return 0): missing or malformed skeleton or weight arrays,
 * a non-rigid WorldTransform for DQS; the message names the array, joint or vertex.
 *
 * The computation is ExecuteSkinning (mesh, posed skeleton -> output), which RequestData calls with
 * its inputs; its step SkinArrays (the skinned points and normals, without building an output) is
 * what vtkRigAnimation calls directly, without a pipeline, on the filter object it holds (one
 * executive for its blendshapes-then-skinning frame). The output arrays are kept and overwritten in
 * place while nobody else holds them (private/vtkAnimKitKeptArrays.h); the caches above live in
 * the filter object either way.
 *
 * Executive: outside ParaView (which installs its own vtkPVCompositeDataPipeline on every proxy)
 * the filter runs under a vtkStreamingDemandDrivenPipeline rather than VTK's default
 * vtkCompositeDataPipeline: its inputs are single data sets, never iterated over composite blocks,
 * and the composite executive's extra per-request work (composite key copies, input iteration
 * checks) was a fifth of the fixed cost of a blendshapes-then-skinning frame.
 */
#ifndef vtkLinearBlendSkinning_h
#define vtkLinearBlendSkinning_h

#include "AnimKitFiltersModule.h"
#include "vtkPointSetAlgorithm.h"

class vtkAlgorithmOutput;
class vtkDataArray;
class vtkPoints;
class vtkDataObject;
class vtkPointSet;
class vtkPolyData;

class ANIMKITFILTERS_EXPORT vtkLinearBlendSkinning : public vtkPointSetAlgorithm
{
public:
  static vtkLinearBlendSkinning* New();
  vtkTypeMacro(vtkLinearBlendSkinning, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    LINEAR = 0,
    DUAL_QUATERNION = 1
  };

  ///@{
  /// Convenience: the bind mesh is port 0, the posed skeleton port 1.
  void SetMeshConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetMeshData(vtkDataObject* data) { this->SetInputData(0, data); }
  void SetSkeletonConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetSkeletonData(vtkDataObject* data) { this->SetInputData(1, data); }
  ///@}

  ///@{
  /// Skinning method: LINEAR (LBS, default) or DUAL_QUATERNION (DQS).
  vtkSetClampMacro(Method, int, LINEAR, DUAL_QUATERNION);
  vtkGetMacro(Method, int);
  void SetMethodToLinear() { this->SetMethod(LINEAR); }
  void SetMethodToDualQuaternion() { this->SetMethod(DUAL_QUATERNION); }
  ///@}

  ///@{
  /// Transform the mesh's point normals (default on).
  vtkSetMacro(TransformNormals, vtkTypeBool);
  vtkGetMacro(TransformNormals, vtkTypeBool);
  vtkBooleanMacro(TransformNormals, vtkTypeBool);
  ///@}

  ///@{
  /// Reject weights whose rows do not sum to one (within 1e-6) instead of renormalizing them
  /// (default off).
  vtkSetMacro(StrictWeights, vtkTypeBool);
  vtkGetMacro(StrictWeights, vtkTypeBool);
  vtkBooleanMacro(StrictWeights, vtkTypeBool);
  ///@}

  ///@{
  /// Influences kept per vertex when the weights come in the dense per-joint form, 1 to 16
  /// (default 4).
  vtkSetClampMacro(MaximumInfluences, int, 1, 16);
  vtkGetMacro(MaximumInfluences, int);
  ///@}

  ///@{
  /// After an update: the number of vertices whose weights were renormalized, and whether the
  /// weights came in the dense per-joint form.
  vtkGetMacro(NumberOfNormalizedVertices, vtkIdType);
  vtkGetMacro(DenseWeightsConverted, bool);
  ///@}

protected:
  vtkLinearBlendSkinning();
  ~vtkLinearBlendSkinning() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  vtkExecutive* CreateDefaultExecutive() override;
  int ExecuteInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Skins `mesh` (the bind mesh with its weight arrays) by `skeleton` (the posed skeleton) into
  /// `output` with the filter's settings and caches, outside the executive: what RequestData
  /// computes from its two inputs (no time stamp). Returns 1, or 0 after vtkErrorMacro with the
  /// output empty (a null `mesh` or `skeleton` is reported as the missing input port).
  int ExecuteSkinning(vtkPointSet* mesh, vtkPolyData* skeleton, vtkPointSet* output);

  /// What one skinning computes: the skinned points and, when normals were given, the skinned
  /// normals (of the given normals' type and name). The filter's own arrays, overwritten in place
  /// by its next skinning when nobody else holds them: valid until then.
  struct SkinnedArrays
  {
    vtkPoints* Points = nullptr;
    vtkDataArray* Normals = nullptr;
  };

  /// The step of ExecuteSkinning that a caller assembling its own output (vtkRigAnimation) shares:
  /// skins `points` (3 components, one tuple per point of `mesh`; null: nothing to skin) and
  /// `normals` (may be null) with the weights of `mesh` by `skeleton`. Returns 1, or 0 after
  /// vtkErrorMacro with `skinned` empty.
  int SkinArrays(
    vtkPointSet* mesh, vtkDataArray* points, vtkDataArray* normals, vtkPolyData* skeleton, SkinnedArrays& skinned);

  /// Puts `skinned` into `output` (a shallow copy of the mesh): the points, and the skinned normals
  /// in place of `normals` (the normals that were skinned).
  static void AddSkinnedArrays(const SkinnedArrays& skinned, vtkDataArray* normals, vtkPointSet* output);

  int Method = LINEAR;
  vtkTypeBool TransformNormals = 1;
  vtkTypeBool StrictWeights = 0;
  int MaximumInfluences = 4;
  vtkIdType NumberOfNormalizedVertices = 0;
  bool DenseWeightsConverted = false;

private:
  friend class vtkRigAnimation;

  vtkLinearBlendSkinning(const vtkLinearBlendSkinning&) = delete;
  void operator=(const vtkLinearBlendSkinning&) = delete;

  struct Internals;
  Internals* Impl;
};

#endif
