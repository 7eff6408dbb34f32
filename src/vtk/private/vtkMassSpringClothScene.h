// The state that vtkMassSpringClothBase keeps between requests (internal, not wrapped): the scene
// built from the filter's properties and inputs, one frame cache per integrator, and what they
// were built from. Included by the .cxx of vtkMassSpringClothBase and of its subclasses.
#pragma once

#include "vtkMassSpringClothBase.h"

#include "ClothPipeline.h"

#include <memory>
#include <string>
#include <vector>

struct vtkMassSpringClothBase::vtkScene
{
  std::unique_ptr<animkit::vtkglue::ClothScene> Scene;
  /// One per integrator, in the order UpdateScene was given them.
  std::vector<std::unique_ptr<animkit::vtkglue::FrameCache>> Caches;
  /// The settings of the last UpdateScene (NumberOfFrames may have changed since the caches were
  /// built; the other settings are those of the caches).
  animkit::vtkglue::ClothSettings Settings;
  /// What the caches were built from: the settings' fingerprint followed by the integrators, and
  /// the MTimes of the input data objects. Values, not the filter's MTime: toggling abort flags
  /// keeps the caches.
  std::vector<double> Key;
  std::vector<vtkMTimeType> InputTimes;
  /// GetStatus(): the status of the cached runs, set by the subclass after it advanced them.
  std::string Status;

  /// Drops the scene and the caches.
  void Reset()
  {
    this->Caches.clear();
    this->Scene.reset();
    this->Key.clear();
    this->InputTimes.clear();
    this->Status.clear();
  }
};
