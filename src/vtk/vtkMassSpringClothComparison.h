/**
 * @class vtkMassSpringClothComparison
 * @brief The same mass-spring cloth scene run side by side with several integrators from one
 * initial state, for comparing their accuracy, energy drift and stability with linked time.
 *
 * Scene, inputs and time stepping are those of vtkMassSpringCloth: the properties of their common
 * base vtkMassSpringClothBase (same names, ranges, defaults and meaning), except that the
 * integrators are chosen by the Compare* flags instead of Integrator (all five by default).
 * Port 0 carries a vtkMultiBlockDataSet, not polydata: GetOutput returns it.
 *
 * Output port 0: a vtkMultiBlockDataSet with one block per selected integrator, in the order
 * ExplicitEuler, SymplecticEuler, RK4, ImplicitEuler, LocalGlobal; the block name
 * (vtkCompositeDataSet::NAME) is the integrator's name, and each block is the cloth polydata that
 * vtkMassSpringCloth would output for that integrator (arrays Velocity, Force, Pinned, Strain,
 * EnergyDensity; field data Status, Frame, Time, StepsTaken).
 * Output port 1: one combined energy vtkTable, one row per output frame up to the requested one,
 * with a `Time` column and, per integrator, the columns of vtkMassSpringCloth's energy table with
 * the integrator's name as suffix after an underscore (Kinetic_RK4, Total_SymplecticEuler,
 * RelativeDrift_ImplicitEuler, ...; all double). After an integrator diverges its cells are NaN.
 * Its field data holds `Integrator` (the names, in block order) and `Status` (one entry per
 * integrator: "ok" or the divergence).
 *
 * Time (TIME_STEPS, frame caches per integrator, invalidation on any change), progress, abort and
 * errors behave as in vtkMassSpringCloth.
 */
#ifndef vtkMassSpringClothComparison_h
#define vtkMassSpringClothComparison_h

#include "AnimKitFiltersModule.h"
#include "vtkMassSpringClothBase.h"

class vtkMultiBlockDataSet;

class ANIMKITFILTERS_EXPORT vtkMassSpringClothComparison : public vtkMassSpringClothBase
{
public:
  static vtkMassSpringClothComparison* New();
  vtkTypeMacro(vtkMassSpringClothComparison, vtkMassSpringClothBase);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Which integrators run (each on by default).
  vtkSetMacro(CompareExplicitEuler, vtkTypeBool);
  vtkGetMacro(CompareExplicitEuler, vtkTypeBool);
  vtkBooleanMacro(CompareExplicitEuler, vtkTypeBool);
  vtkSetMacro(CompareSymplecticEuler, vtkTypeBool);
  vtkGetMacro(CompareSymplecticEuler, vtkTypeBool);
  vtkBooleanMacro(CompareSymplecticEuler, vtkTypeBool);
  vtkSetMacro(CompareRK4, vtkTypeBool);
  vtkGetMacro(CompareRK4, vtkTypeBool);
  vtkBooleanMacro(CompareRK4, vtkTypeBool);
  vtkSetMacro(CompareImplicitEuler, vtkTypeBool);
  vtkGetMacro(CompareImplicitEuler, vtkTypeBool);
  vtkBooleanMacro(CompareImplicitEuler, vtkTypeBool);
  vtkSetMacro(CompareLocalGlobal, vtkTypeBool);
  vtkGetMacro(CompareLocalGlobal, vtkTypeBool);
  vtkBooleanMacro(CompareLocalGlobal, vtkTypeBool);
  ///@}

  ///@{
  /// The multiblock output (port 0; nullptr for port 1, the table: use GetOutputDataObject(1)).
  vtkMultiBlockDataSet* GetOutput();
  vtkMultiBlockDataSet* GetOutput(int port);
  ///@}

protected:
  vtkMassSpringClothComparison();
  ~vtkMassSpringClothComparison() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  /// The integrators whose Compare* flag is on, in block order (an error when none is).
  bool SelectIntegrators(std::vector<int>& integrators) override;
  /// Advances the integrators' caches one after the other.
  bool AdvanceTo(int k) override;
  /// One block per integrator and the combined energy table, of frame k.
  void FillOutputs(int k, vtkDataObject* output, vtkTable* table) override;

  vtkTypeBool CompareExplicitEuler;
  vtkTypeBool CompareSymplecticEuler;
  vtkTypeBool CompareRK4;
  vtkTypeBool CompareImplicitEuler;
  vtkTypeBool CompareLocalGlobal;

private:
  vtkMassSpringClothComparison(const vtkMassSpringClothComparison&) = delete;
  void operator=(const vtkMassSpringClothComparison&) = delete;
};

#endif
