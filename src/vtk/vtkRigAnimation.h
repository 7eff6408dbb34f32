/**
 * @class vtkRigAnimation
 * @brief Evaluates a rig over time: keyframed blendshapes, then skinning by the keyframed skeleton.
 *
 * Input: the rig multiblock of vtkRigBuilder (blocks "Mesh", "Skeleton", "BlendShapes"; the
 * keyframe tracks are field arrays of the Skeleton block), e.g. read from a .vtm file. At pipeline
 * time t (seconds) the filter
 *  1. evaluates the blendshape weight tracks (animkit::KeyframeTrack) and blends the targets onto
 *     the bind mesh as vtkBlendShapeFilter does: F = F0 + sum_i w_i(t) (F_i - F0);
 *  2. evaluates the joint tracks (animkit::QuaternionTrack for rotations, KeyframeTrack for
 *     translation offsets): LocalRotation_j(t) = BindLocalRotation_j q_j(t),
 *     LocalTranslation_j(t) = BindLocalTranslation_j + d_j(t) (joints without keys keep the bind);
 *  3. skins the blended mesh as vtkLinearBlendSkinning does (LBS or DQS) by that pose.
 * Steps 1 and 3 are the public filters' own computation (vtkBlendShapeFilter::BlendArrays,
 * vtkLinearBlendSkinning::SkinArrays, the steps of their RequestData) called directly on filter
 * objects this filter holds, with no internal pipeline and no intermediate mesh: the blended arrays
 * feed the skinning, and the output is assembled once. Outputs, arrays and error messages are those
 * of the two filters in a pipeline.
 *
 * Outputs: port 0, the animated mesh (vtkPolyData); port 1, the posed skeleton (vtkPolyData).
 * Time: TIME_RANGE is the keys' time span (merged with the input's), TIME_STEPS its samples at
 * FramesPerSecond (both ends included); DATA_TIME_STEP is stamped on the outputs.
 *
 * Errors (vtkErrorMacro, empty outputs, return 0): a missing block, a key naming an unknown joint
 * or target index, bad weights; messages name the block, array, joint or key.
 *
 * Cost per frame: one executive pass (this filter's) and one shallow copy of the bind mesh and of
 * the posed skeleton on top of the blend and the skinning (GetLastRequestTimes splits it). The
 * skinning step reuses its bone matrices while the evaluated pose is unchanged, the blend is kept
 * while the evaluated weights are unchanged, and the skinned mesh while neither changed. Outside
 * ParaView the filter, like the two filters, runs under a vtkStreamingDemandDrivenPipeline (the
 * rig input is taken whole, not iterated block by block).
 */
#ifndef vtkRigAnimation_h
#define vtkRigAnimation_h

#include "AnimKitFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class ANIMKITFILTERS_EXPORT vtkRigAnimation : public vtkPolyDataAlgorithm
{
public:
  static vtkRigAnimation* New();
  vtkTypeMacro(vtkRigAnimation, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Skinning method: 0 linear blend (default), 1 dual quaternion (vtkLinearBlendSkinning).
  vtkSetClampMacro(SkinningMethod, int, 0, 1);
  vtkGetMacro(SkinningMethod, int);
  void SetSkinningMethodToLinear() { this->SetSkinningMethod(0); }
  void SetSkinningMethodToDualQuaternion() { this->SetSkinningMethod(1); }
  ///@}

  ///@{
  /// Recompute area-weighted normals after the blend and transform them by the skinning (default
  /// on).
  vtkSetMacro(ComputeNormals, vtkTypeBool);
  vtkGetMacro(ComputeNormals, vtkTypeBool);
  vtkBooleanMacro(ComputeNormals, vtkTypeBool);
  ///@}

  ///@{
  /// Samples per second of the advertised TIME_STEPS over the keys' span (1 to 1000, default 24).
  vtkSetClampMacro(FramesPerSecond, double, 1.0, 1000.0);
  vtkGetMacro(FramesPerSecond, double);
  ///@}

  ///@{
  /// After an update: the blendshape weights used (in target order).
  int GetNumberOfEvaluatedWeights();
  double GetEvaluatedWeight(int index);
  ///@}

  /// Wall-clock seconds of the last RequestData: { blend step, skinning step, the whole
  /// RequestData } (a step reused from the frame before counts 0): the rest of the third is this
  /// filter's own work (track evaluation, assembling the outputs), and the executive's pass comes on
  /// top of it.
  vtkGetVector3Macro(LastRequestTimes, double);

protected:
  vtkRigAnimation();
  ~vtkRigAnimation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  vtkExecutive* CreateDefaultExecutive() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int SkinningMethod = 0;
  vtkTypeBool ComputeNormals = 1;
  double FramesPerSecond = 24.0;
  double LastRequestTimes[3] = { 0.0, 0.0, 0.0 };

private:
  vtkRigAnimation(const vtkRigAnimation&) = delete;
  void operator=(const vtkRigAnimation&) = delete;

  struct Internals;
  Internals* Impl;
};

#endif
