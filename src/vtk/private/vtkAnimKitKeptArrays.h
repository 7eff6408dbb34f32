// Output arrays kept from one execution to the next (private to the AnimKit VTK module).
//
// A filter that writes the same arrays every frame (the cloth's points and velocities, the blended
// and the skinned points) keeps them in slots and overwrites them in place when nobody else holds
// them: reference count 1, i.e. the filter's output has been initialized (which releases its
// references) and no consumer kept one (a shallow copy downstream, a cached time step, a Python
// variable). An array still held elsewhere is left untouched and the slot gets a new one, so data
// handed out earlier never changes under its holder. Overwriting warm memory instead of a fresh
// allocation saves the page faults and the zeroing of a new block at every frame (a 100k-vertex
// float mesh is 1.2 MB, above malloc's threshold for returning memory to the system).
#pragma once

#include "vtkDataArray.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"

namespace vtkAnimKitKeptArrays
{

namespace detail
{
/// The body of both Writable: `slot` kept when only it holds an array of `components` components
/// that `fits` accepts, else replaced by make(); then sized to `tuples`, named and marked modified.
template <typename ArrayT, typename Make, typename Fits>
ArrayT* Refit(vtkSmartPointer<ArrayT>& slot, const char* name, int components, vtkIdType tuples, Make&& make,
  Fits&& fits)
{
  if (!slot || slot->GetReferenceCount() != 1 || slot->GetNumberOfComponents() != components || !fits(slot.Get()))
  {
    slot = make();
    slot->SetNumberOfComponents(components);
  }
  if (slot->GetNumberOfTuples() != tuples)
  {
    slot->SetNumberOfTuples(tuples);
  }
  slot->SetName(name);
  slot->Modified();
  return slot;
}
} // namespace detail

/// `slot` made writable with `tuples` tuples of `components` components of type `ArrayT`, named
/// `name` and marked modified: the kept array when only `slot` holds it, else a new one (which
/// replaces it in `slot`). Its values are the previous frame's (or uninitialized): the caller
/// overwrites them all.
template <typename ArrayT>
ArrayT* Writable(vtkSmartPointer<ArrayT>& slot, const char* name, int components, vtkIdType tuples)
{
  return detail::Refit(
    slot, name, components, tuples, [] { return vtkSmartPointer<ArrayT>::New(); }, [](ArrayT*) { return true; });
}

/// The same for an array whose type is chosen at run time (VTK_FLOAT, VTK_DOUBLE, ...).
inline vtkDataArray* Writable(
  vtkSmartPointer<vtkDataArray>& slot, int dataType, const char* name, int components, vtkIdType tuples)
{
  return detail::Refit(
    slot, name, components, tuples,
    [dataType] {
      vtkSmartPointer<vtkDataArray> a;
      a.TakeReference(vtkDataArray::CreateDataArray(dataType));
      return a;
    },
    [dataType](vtkDataArray* a) { return a->GetDataType() == dataType; });
}

/// `slot` made writable as `n` points of type `dataType` (VTK_FLOAT or VTK_DOUBLE) whose data
/// array is named `name`, marked modified: the kept points when only `slot` holds them and their
/// array, else new ones.
inline vtkPoints* WritablePoints(vtkSmartPointer<vtkPoints>& slot, int dataType, const char* name, vtkIdType n)
{
  if (!slot || slot->GetReferenceCount() != 1 || slot->GetData()->GetReferenceCount() != 1 ||
    slot->GetDataType() != dataType)
  {
    slot = vtkSmartPointer<vtkPoints>::New();
    slot->SetDataType(dataType);
  }
  if (slot->GetNumberOfPoints() != n)
  {
    slot->SetNumberOfPoints(n);
  }
  slot->GetData()->SetName(name);
  slot->GetData()->Modified();
  slot->Modified();
  return slot;
}

} // namespace vtkAnimKitKeptArrays
