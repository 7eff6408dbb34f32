<ServerManagerConfiguration>
  <!-- Mass-spring cloth: the time-aware simulation filter and its side-by-side comparison of integrators. Ranges equal the setters' clamps in vtkMassSpringClothBase.h (the shared properties), vtkMassSpringCloth.h and vtkMassSpringClothComparison.h. -->
  <ProxyGroup name="filters">
    <SourceProxy name="MassSpringCloth" class="vtkMassSpringCloth" label="Mass-Spring Cloth">
      <Documentation short_help="Mass-Spring Cloth: mass-spring cloth over time with an energy table." long_help="Simulates a mass-spring cloth (the lecture's mass-spring system) over time with one of five integrators, and outputs the cloth at the requested time (port 0: point arrays Velocity in m/s, Force in N, Pinned; cell arrays Strain, and EnergyDensity per triangle in J/m^2 of rest area or per spring segment in J/m of rest length; field data Status) and the energy ledger up to that time (port 1: a table with one row per frame, columns Time, Kinetic, StructuralPotential, ShearPotential, BendPotential, GravityPotential, WindWork, ContactWork, PinWork, Dissipated, Total, RelativeDrift, MaxStrain, Iterations, Residual; energies in J; Total = Kinetic + potentials + Dissipated - WindWork - ContactWork - PinWork, constant for the exact motion, where ContactWork is the spring and gravity energy the obstacles add by moving vertices out of them and PinWork the work of driven pins, 0 for fixed pins). Frames are cached: playing forward costs one frame of steps, going back costs nothing, changing a property restarts the simulation. Without input it is a source of a regular grid.">Simulates a mass-spring cloth (the lecture's mass-spring system) over time with one of five integrators, and outputs the cloth at the requested time (port 0: point arrays Velocity in m/s, Force in N, Pinned; cell arrays Strain, and EnergyDensity per triangle in J/m^2 of rest area or per spring segment in J/m of rest length; field data Status) and the energy ledger up to that time (port 1: a table with one row per frame, columns Time, Kinetic, StructuralPotential, ShearPotential, BendPotential, GravityPotential, WindWork, ContactWork, PinWork, Dissipated, Total, RelativeDrift, MaxStrain, Iterations, Residual; energies in J; Total = Kinetic + potentials + Dissipated - WindWork - ContactWork - PinWork, constant for the exact motion, where ContactWork is the spring and gravity energy the obstacles add by moving vertices out of them and PinWork the work of driven pins, 0 for fixed pins). Frames are cached: playing forward costs one frame of steps, going back costs nothing, changing a property restarts the simulation. Without input it is a source of a regular grid.</Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0" null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional cloth: triangles become cloth (a structural spring per edge, a bend spring across each interior edge), lines become springs (each polyline segment a structural spring). Optional point arrays: Mass (kg), Velocity (m/s, initial), Pinned (non-zero = fixed). Any other cell type is an error. The input is the initial state: it is read once, without a time. When empty, the filter is a source of the grid defined by Resolution, Size, Origin and Pins.</Documentation>
      </InputProperty>
      <InputProperty name="Obstacles" command="AddInputConnection" clean_command="RemoveAllObstacles" port_index="1" multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional static obstacles: any polydata with triangles (polygons and strips are triangulated). An obstacle without triangles is an error.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Integrator" label="Integrator" command="SetIntegrator" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Explicit Euler"/>
          <Entry value="1" text="Symplectic Euler"/>
          <Entry value="2" text="RK4"/>
          <Entry value="3" text="Implicit Euler"/>
          <Entry value="4" text="Local/Global"/>
        </EnumerationDomain>
        <Documentation>Time integrator: explicit Euler (the lecture's v += a h, p += v h), symplectic Euler (v += a h, p += v_new h), the lecture's RK4, implicit Euler, or local/global (Liu, Bargteil, O'Brien, Kavan 2013).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeStep" label="Time Step" command="SetTimeStep" number_of_elements="1" default_values="0.0005">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Time step h of the integrator (s). Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Substeps" label="Substeps" command="SetSubsteps" number_of_elements="1" default_values="40">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Integrator steps per output frame: frame k is the state at t = k * Substeps * TimeStep.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfFrames" label="Number Of Frames" command="SetNumberOfFrames" number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Output frames after the initial state; the filter advertises NumberOfFrames + 1 time steps 0, Substeps*TimeStep, ...</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImplicitSolver" label="Implicit Solver" command="SetImplicitSolver" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Baraff-Witkin CG"/>
          <Entry value="1" text="Baraff-Witkin Direct"/>
          <Entry value="2" text="Newton"/>
        </EnumerationDomain>
        <Documentation>How Implicit Euler solves each step: Baraff-Witkin's one linearized step with conjugate gradients or a sparse direct solver, or full Newton with a line search.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Iterations" label="Iterations" command="SetIterations" number_of_elements="1" default_values="10">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Iterations per step of Newton (Implicit Euler) and of the local/global solver.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" label="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1e-10">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Relative residual (Newton, CG) or relative objective change (local/global) at which the implicit solvers stop (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralStiffness" label="Structural Stiffness" command="SetStructuralStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the structural springs (N/m); the lecture's [i,j]-[i,j+1], [i,j]-[i+1,j], every mesh edge and every line segment.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearStiffness" label="Shear Stiffness" command="SetShearStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the shear springs (N/m): [i,j]-[i+1,j+1], [i+1,j]-[i,j+1] of the grid.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendStiffness" label="Bend Stiffness" command="SetBendStiffness" number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the bend (flexion) springs (N/m): [i,j]-[i,j+2], [i,j]-[i+2,j] of the grid, across interior edges of a mesh.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralDamping" label="Structural Damping" command="SetStructuralDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the structural springs (N s/m), along the spring: the lecture's kd (v1-v2).(p1-p2)/|p1-p2| term.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearDamping" label="Shear Damping" command="SetShearDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the shear springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendDamping" label="Bend Damping" command="SetBendDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the bend springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RestLengthScale" label="Rest Length Scale" command="SetRestLengthScale" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.01" max="100"/>
        <Documentation>Rest length of every spring = its initial length times this factor (dimensionless; below 1 pre-tensions the cloth).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mass" label="Mass" command="SetMass" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Total mass (kg), spread evenly over the grid or by area over a mesh, when the input has no Mass point array. Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gravity" label="Gravity" command="SetGravity" number_of_elements="3" default_values="0 0 -9.81">
        <Documentation>Gravitational acceleration (m/s^2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Wind" label="Wind" command="SetWind" number_of_elements="3" default_values="0 0 0">
        <Documentation>Mean wind velocity (m/s). It acts on triangles only, through the drag and lift coefficients.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDensity" label="Air Density" command="SetAirDensity" number_of_elements="1" default_values="1.2">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air density rho (kg/m^3) in the aerodynamic force.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DragCoefficient" label="Drag Coefficient" command="SetDragCoefficient" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Drag coefficient C_d (dimensionless): per triangle f = 1/2 rho C_d A |u_n| u_n n, u the wind relative to the triangle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LiftCoefficient" label="Lift Coefficient" command="SetLiftCoefficient" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-100" max="100"/>
        <Documentation>Lift coefficient C_l (dimensionless): force perpendicular to the relative wind.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustAmplitude" label="Gust Amplitude" command="SetGustAmplitude" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Relative gust amplitude a: wind(t) = Wind (1 + a sin(2 pi f t)) (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustFrequency" label="Gust Frequency" command="SetGustFrequency" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Gust frequency f (Hz).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDamping" label="Air Damping" command="SetAirDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air damping c (1/s): a force -c m v on every vertex.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Thickness" label="Thickness" command="SetThickness" number_of_elements="1" default_values="0.01">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Collision thickness (m): vertices are kept at least this far from every obstacle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Friction" label="Friction" command="SetFriction" number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Coulomb friction coefficient of all obstacles (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GroundPlane" label="Ground Plane" command="SetGroundPlane" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a ground plane obstacle through GroundOrigin with normal GroundNormal.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GroundOrigin" label="Ground Origin" command="SetGroundOrigin" number_of_elements="3" default_values="0 0 -1">
        <Documentation>A point of the ground plane (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GroundNormal" label="Ground Normal" command="SetGroundNormal" number_of_elements="3" default_values="0 0 1">
        <Documentation>Outward normal of the ground plane (normalized by the filter; must not be zero).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Sphere" label="Sphere" command="SetSphere" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a sphere obstacle of center SphereCenter and radius SphereRadius.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SphereCenter" label="Sphere Center" command="SetSphereCenter" number_of_elements="3" default_values="0.5 0.5 -0.5">
        <Documentation>Center of the sphere obstacle (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SphereRadius" label="Sphere Radius" command="SetSphereRadius" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Radius of the sphere obstacle (m); must be greater than 0 when Sphere is on.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" label="Resolution" command="SetResolution" number_of_elements="2" default_values="20 20">
        <IntRangeDomain name="range" min="2 2" max="10000 10000"/>
        <Documentation>Grid vertices along x and along y (source mode, when Input is empty).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Size" label="Size" command="SetSize" number_of_elements="2" default_values="1 1">
        <DoubleRangeDomain name="range" min="0 0" max="1000000 1000000"/>
        <Documentation>Grid width along x and height along y (m; source mode). Each must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" label="Origin" command="SetOrigin" number_of_elements="3" default_values="0 0 0">
        <Documentation>Corner of the grid (m; source mode): the grid spans [Origin, Origin + Size] in x and y at z = Origin[2].</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Pins" label="Pins" command="SetPins" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None"/>
          <Entry value="1" text="Top Corners"/>
          <Entry value="2" text="Top Edge"/>
        </EnumerationDomain>
        <Documentation>Pinned vertices of the grid (source mode): none, the two corners of the top edge (y = Origin[1] + Size[1]), or the whole top edge. With an input, use a Pinned point array instead.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeForce" label="Compute Force" command="SetComputeForce" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Adds the point array Force (N, 3 components per vertex): the net force of the springs, gravity, wind and air damping at the shown state (contact corrections are not forces). It costs one extra force evaluation per shown frame; turn it off when only the motion is wanted. Changing it keeps the cached frames.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCellDiagnostics" label="Compute Strain and Energy Density" command="SetComputeCellDiagnostics" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Adds the cell arrays Strain and EnergyDensity (one value per cell). Triangles: Strain is the signed strain (l - l0) / l0 (dimensionless; positive stretched, negative compressed) of largest magnitude among the springs along the triangle's edges, EnergyDensity (J/m^2) is the springs' elastic energy 1/2 ks (l - l0)^2 spread over the rest area (each spring's energy split between its two vertices, each vertex's share divided by its rest area, summed over the triangle's corners), so EnergyDensity times the rest area, summed over the triangles, is the elastic energy. Line segments: the segment's spring strain and its energy per unit rest length (J/m). They cost one pass over the springs and the cells per shown frame. Changing it keeps the cached frames.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>Output times (s): frame k at k * Substeps * TimeStep, k = 0 .. NumberOfFrames.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="NumberOfStepsTaken" command="GetNumberOfStepsTaken" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Integrator steps taken since the frame cache was last discarded (a request for one more frame adds Substeps).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="NumberOfCachedFrames" command="GetNumberOfCachedFrames" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Frames held in the cache (the initial state counts as one).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Status" command="GetStatus" information_only="1" number_of_elements="1">
        <SimpleStringInformationHelper/>
        <Documentation>"ok", or "diverged at step k (t = ...): cause" once the cached run has diverged.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Integrator">
        <Property name="Integrator"/>
        <Property name="TimeStep"/>
        <Property name="Substeps"/>
        <Property name="NumberOfFrames"/>
        <Property name="ImplicitSolver"/>
        <Property name="Iterations"/>
        <Property name="Tolerance"/>
      </PropertyGroup>
      <PropertyGroup label="Springs">
        <Property name="StructuralStiffness"/>
        <Property name="ShearStiffness"/>
        <Property name="BendStiffness"/>
        <Property name="StructuralDamping"/>
        <Property name="ShearDamping"/>
        <Property name="BendDamping"/>
        <Property name="RestLengthScale"/>
      </PropertyGroup>
      <PropertyGroup label="Forces">
        <Property name="Mass"/>
        <Property name="Gravity"/>
        <Property name="Wind"/>
        <Property name="AirDensity"/>
        <Property name="DragCoefficient"/>
        <Property name="LiftCoefficient"/>
        <Property name="GustAmplitude"/>
        <Property name="GustFrequency"/>
        <Property name="AirDamping"/>
      </PropertyGroup>
      <PropertyGroup label="Collisions">
        <Property name="Thickness"/>
        <Property name="Friction"/>
        <Property name="GroundPlane"/>
        <Property name="GroundOrigin"/>
        <Property name="GroundNormal"/>
        <Property name="Sphere"/>
        <Property name="SphereCenter"/>
        <Property name="SphereRadius"/>
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="ComputeForce"/>
        <Property name="ComputeCellDiagnostics"/>
      </PropertyGroup>
      <PropertyGroup label="Grid">
        <Property name="Resolution"/>
        <Property name="Size"/>
        <Property name="Origin"/>
        <Property name="Pins"/>
      </PropertyGroup>
      <OutputPort name="Cloth" index="0"/>
      <OutputPort name="Energy" index="1"/>
      <Hints>
        <ShowInMenu category="AnimKit"/>
        <View type="XYChartView" port="1"/>
      </Hints>
    </SourceProxy>
    <SourceProxy name="MassSpringClothComparison" class="vtkMassSpringClothComparison" label="Mass-Spring Cloth Comparison">
      <Documentation short_help="Mass-Spring Cloth Comparison: mass-spring cloth over time with an energy table." long_help="Runs the same mass-spring cloth scene with several integrators from one initial state. Port 0: a multiblock with one cloth per selected integrator (block name = integrator name: ExplicitEuler, SymplecticEuler, RK4, ImplicitEuler, LocalGlobal), each with the arrays of Mass-Spring Cloth and its own Status. Port 1: one energy table with a Time column and, per integrator, the Mass-Spring Cloth energy columns suffixed by the integrator name (for example Total_RK4, RelativeDrift_SymplecticEuler); rows after an integrator's divergence are NaN for that integrator.">Runs the same mass-spring cloth scene with several integrators from one initial state. Port 0: a multiblock with one cloth per selected integrator (block name = integrator name: ExplicitEuler, SymplecticEuler, RK4, ImplicitEuler, LocalGlobal), each with the arrays of Mass-Spring Cloth and its own Status. Port 1: one energy table with a Time column and, per integrator, the Mass-Spring Cloth energy columns suffixed by the integrator name (for example Total_RK4, RelativeDrift_SymplecticEuler); rows after an integrator's divergence are NaN for that integrator.</Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0" null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional cloth: triangles become cloth (a structural spring per edge, a bend spring across each interior edge), lines become springs (each polyline segment a structural spring). Optional point arrays: Mass (kg), Velocity (m/s, initial), Pinned (non-zero = fixed). Any other cell type is an error. The input is the initial state: it is read once, without a time. When empty, the filter is a source of the grid defined by Resolution, Size, Origin and Pins.</Documentation>
      </InputProperty>
      <InputProperty name="Obstacles" command="AddInputConnection" clean_command="RemoveAllObstacles" port_index="1" multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional static obstacles: any polydata with triangles (polygons and strips are triangulated). An obstacle without triangles is an error.</Documentation>
      </InputProperty>
      <IntVectorProperty name="CompareExplicitEuler" label="Compare Explicit Euler" command="SetCompareExplicitEuler" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Include explicit Euler (block ExplicitEuler).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompareSymplecticEuler" label="Compare Symplectic Euler" command="SetCompareSymplecticEuler" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Include symplectic Euler (block SymplecticEuler).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompareRK4" label="Compare RK4" command="SetCompareRK4" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Include RK4 (block RK4).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompareImplicitEuler" label="Compare Implicit Euler" command="SetCompareImplicitEuler" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Include implicit Euler (block ImplicitEuler).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompareLocalGlobal" label="Compare Local Global" command="SetCompareLocalGlobal" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Include local/global (block LocalGlobal).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeStep" label="Time Step" command="SetTimeStep" number_of_elements="1" default_values="0.0005">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Time step h of the integrator (s). Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Substeps" label="Substeps" command="SetSubsteps" number_of_elements="1" default_values="40">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Integrator steps per output frame: frame k is the state at t = k * Substeps * TimeStep.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfFrames" label="Number Of Frames" command="SetNumberOfFrames" number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Output frames after the initial state; the filter advertises NumberOfFrames + 1 time steps 0, Substeps*TimeStep, ...</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImplicitSolver" label="Implicit Solver" command="SetImplicitSolver" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Baraff-Witkin CG"/>
          <Entry value="1" text="Baraff-Witkin Direct"/>
          <Entry value="2" text="Newton"/>
        </EnumerationDomain>
        <Documentation>How Implicit Euler solves each step: Baraff-Witkin's one linearized step with conjugate gradients or a sparse direct solver, or full Newton with a line search.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Iterations" label="Iterations" command="SetIterations" number_of_elements="1" default_values="10">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Iterations per step of Newton (Implicit Euler) and of the local/global solver.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" label="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1e-10">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Relative residual (Newton, CG) or relative objective change (local/global) at which the implicit solvers stop (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralStiffness" label="Structural Stiffness" command="SetStructuralStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the structural springs (N/m); the lecture's [i,j]-[i,j+1], [i,j]-[i+1,j], every mesh edge and every line segment.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearStiffness" label="Shear Stiffness" command="SetShearStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the shear springs (N/m): [i,j]-[i+1,j+1], [i+1,j]-[i,j+1] of the grid.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendStiffness" label="Bend Stiffness" command="SetBendStiffness" number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the bend (flexion) springs (N/m): [i,j]-[i,j+2], [i,j]-[i+2,j] of the grid, across interior edges of a mesh.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralDamping" label="Structural Damping" command="SetStructuralDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the structural springs (N s/m), along the spring: the lecture's kd (v1-v2).(p1-p2)/|p1-p2| term.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearDamping" label="Shear Damping" command="SetShearDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the shear springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendDamping" label="Bend Damping" command="SetBendDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the bend springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RestLengthScale" label="Rest Length Scale" command="SetRestLengthScale" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.01" max="100"/>
        <Documentation>Rest length of every spring = its initial length times this factor (dimensionless; below 1 pre-tensions the cloth).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mass" label="Mass" command="SetMass" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Total mass (kg), spread evenly over the grid or by area over a mesh, when the input has no Mass point array. Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gravity" label="Gravity" command="SetGravity" number_of_elements="3" default_values="0 0 -9.81">
        <Documentation>Gravitational acceleration (m/s^2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Wind" label="Wind" command="SetWind" number_of_elements="3" default_values="0 0 0">
        <Documentation>Mean wind velocity (m/s). It acts on triangles only, through the drag and lift coefficients.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDensity" label="Air Density" command="SetAirDensity" number_of_elements="1" default_values="1.2">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air density rho (kg/m^3) in the aerodynamic force.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DragCoefficient" label="Drag Coefficient" command="SetDragCoefficient" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Drag coefficient C_d (dimensionless): per triangle f = 1/2 rho C_d A |u_n| u_n n, u the wind relative to the triangle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LiftCoefficient" label="Lift Coefficient" command="SetLiftCoefficient" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-100" max="100"/>
        <Documentation>Lift coefficient C_l (dimensionless): force perpendicular to the relative wind.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustAmplitude" label="Gust Amplitude" command="SetGustAmplitude" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Relative gust amplitude a: wind(t) = Wind (1 + a sin(2 pi f t)) (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustFrequency" label="Gust Frequency" command="SetGustFrequency" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Gust frequency f (Hz).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDamping" label="Air Damping" command="SetAirDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air damping c (1/s): a force -c m v on every vertex.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Thickness" label="Thickness" command="SetThickness" number_of_elements="1" default_values="0.01">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Collision thickness (m): vertices are kept at least this far from every obstacle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Friction" label="Friction" command="SetFriction" number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Coulomb friction coefficient of all obstacles (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GroundPlane" label="Ground Plane" command="SetGroundPlane" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a ground plane obstacle through GroundOrigin with normal GroundNormal.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GroundOrigin" label="Ground Origin" command="SetGroundOrigin" number_of_elements="3" default_values="0 0 -1">
        <Documentation>A point of the ground plane (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GroundNormal" label="Ground Normal" command="SetGroundNormal" number_of_elements="3" default_values="0 0 1">
        <Documentation>Outward normal of the ground plane (normalized by the filter; must not be zero).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Sphere" label="Sphere" command="SetSphere" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a sphere obstacle of center SphereCenter and radius SphereRadius.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SphereCenter" label="Sphere Center" command="SetSphereCenter" number_of_elements="3" default_values="0.5 0.5 -0.5">
        <Documentation>Center of the sphere obstacle (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SphereRadius" label="Sphere Radius" command="SetSphereRadius" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Radius of the sphere obstacle (m); must be greater than 0 when Sphere is on.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" label="Resolution" command="SetResolution" number_of_elements="2" default_values="20 20">
        <IntRangeDomain name="range" min="2 2" max="10000 10000"/>
        <Documentation>Grid vertices along x and along y (source mode, when Input is empty).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Size" label="Size" command="SetSize" number_of_elements="2" default_values="1 1">
        <DoubleRangeDomain name="range" min="0 0" max="1000000 1000000"/>
        <Documentation>Grid width along x and height along y (m; source mode). Each must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" label="Origin" command="SetOrigin" number_of_elements="3" default_values="0 0 0">
        <Documentation>Corner of the grid (m; source mode): the grid spans [Origin, Origin + Size] in x and y at z = Origin[2].</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Pins" label="Pins" command="SetPins" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None"/>
          <Entry value="1" text="Top Corners"/>
          <Entry value="2" text="Top Edge"/>
        </EnumerationDomain>
        <Documentation>Pinned vertices of the grid (source mode): none, the two corners of the top edge (y = Origin[1] + Size[1]), or the whole top edge. With an input, use a Pinned point array instead.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>Output times (s): frame k at k * Substeps * TimeStep, k = 0 .. NumberOfFrames.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="NumberOfStepsTaken" command="GetNumberOfStepsTaken" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Integrator steps taken since the frame cache was last discarded (a request for one more frame adds Substeps).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="NumberOfCachedFrames" command="GetNumberOfCachedFrames" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Frames held in the cache (the initial state counts as one).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Status" command="GetStatus" information_only="1" number_of_elements="1">
        <SimpleStringInformationHelper/>
        <Documentation>"ok", or "diverged at step k (t = ...): cause" once the cached run has diverged.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Integrator">
        <Property name="CompareExplicitEuler"/>
        <Property name="CompareSymplecticEuler"/>
        <Property name="CompareRK4"/>
        <Property name="CompareImplicitEuler"/>
        <Property name="CompareLocalGlobal"/>
        <Property name="TimeStep"/>
        <Property name="Substeps"/>
        <Property name="NumberOfFrames"/>
        <Property name="ImplicitSolver"/>
        <Property name="Iterations"/>
        <Property name="Tolerance"/>
      </PropertyGroup>
      <PropertyGroup label="Springs">
        <Property name="StructuralStiffness"/>
        <Property name="ShearStiffness"/>
        <Property name="BendStiffness"/>
        <Property name="StructuralDamping"/>
        <Property name="ShearDamping"/>
        <Property name="BendDamping"/>
        <Property name="RestLengthScale"/>
      </PropertyGroup>
      <PropertyGroup label="Forces">
        <Property name="Mass"/>
        <Property name="Gravity"/>
        <Property name="Wind"/>
        <Property name="AirDensity"/>
        <Property name="DragCoefficient"/>
        <Property name="LiftCoefficient"/>
        <Property name="GustAmplitude"/>
        <Property name="GustFrequency"/>
        <Property name="AirDamping"/>
      </PropertyGroup>
      <PropertyGroup label="Collisions">
        <Property name="Thickness"/>
        <Property name="Friction"/>
        <Property name="GroundPlane"/>
        <Property name="GroundOrigin"/>
        <Property name="GroundNormal"/>
        <Property name="Sphere"/>
        <Property name="SphereCenter"/>
        <Property name="SphereRadius"/>
      </PropertyGroup>
      <PropertyGroup label="Grid">
        <Property name="Resolution"/>
        <Property name="Size"/>
        <Property name="Origin"/>
        <Property name="Pins"/>
      </PropertyGroup>
      <OutputPort name="Cloth" index="0"/>
      <OutputPort name="Energy" index="1"/>
      <Hints>
        <ShowInMenu category="AnimKit"/>
        <View type="XYChartView" port="1"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <!-- The same class as filters/MassSpringCloth without the cloth input, so that the GUI can create the grid from the Sources menu (the Filters menu needs a selected input). -->
    <SourceProxy name="MassSpringClothGrid" class="vtkMassSpringCloth" label="Mass-Spring Cloth Grid">
      <Documentation short_help="Mass-Spring Cloth Grid: mass-spring cloth over time with an energy table." long_help="The source form of Mass-Spring Cloth (same class, same properties and outputs): simulates the regular grid defined by Resolution, Size, Origin and Pins, with optional obstacle meshes. Use Mass-Spring Cloth (Filters menu) to simulate a given triangle mesh or line network instead.">The source form of Mass-Spring Cloth (same class, same properties and outputs): simulates the regular grid defined by Resolution, Size, Origin and Pins, with optional obstacle meshes. Use Mass-Spring Cloth (Filters menu) to simulate a given triangle mesh or line network instead.</Documentation>
      <InputProperty name="Obstacles" command="AddInputConnection" clean_command="RemoveAllObstacles" port_index="1" multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData"/>
        </DataTypeDomain>
        <Hints>
          <Optional/>
        </Hints>
        <Documentation>Optional static obstacles: any polydata with triangles (polygons and strips are triangulated). An obstacle without triangles is an error.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Integrator" label="Integrator" command="SetIntegrator" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Explicit Euler"/>
          <Entry value="1" text="Symplectic Euler"/>
          <Entry value="2" text="RK4"/>
          <Entry value="3" text="Implicit Euler"/>
          <Entry value="4" text="Local/Global"/>
        </EnumerationDomain>
        <Documentation>Time integrator: explicit Euler (the lecture's v += a h, p += v h), symplectic Euler (v += a h, p += v_new h), the lecture's RK4, implicit Euler, or local/global (Liu, Bargteil, O'Brien, Kavan 2013).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimeStep" label="Time Step" command="SetTimeStep" number_of_elements="1" default_values="0.0005">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Time step h of the integrator (s). Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Substeps" label="Substeps" command="SetSubsteps" number_of_elements="1" default_values="40">
        <IntRangeDomain name="range" min="1" max="1000000"/>
        <Documentation>Integrator steps per output frame: frame k is the state at t = k * Substeps * TimeStep.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfFrames" label="Number Of Frames" command="SetNumberOfFrames" number_of_elements="1" default_values="100">
        <IntRangeDomain name="range" min="1" max="100000"/>
        <Documentation>Output frames after the initial state; the filter advertises NumberOfFrames + 1 time steps 0, Substeps*TimeStep, ...</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ImplicitSolver" label="Implicit Solver" command="SetImplicitSolver" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Baraff-Witkin CG"/>
          <Entry value="1" text="Baraff-Witkin Direct"/>
          <Entry value="2" text="Newton"/>
        </EnumerationDomain>
        <Documentation>How Implicit Euler solves each step: Baraff-Witkin's one linearized step with conjugate gradients or a sparse direct solver, or full Newton with a line search.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Iterations" label="Iterations" command="SetIterations" number_of_elements="1" default_values="10">
        <IntRangeDomain name="range" min="1" max="10000"/>
        <Documentation>Iterations per step of Newton (Implicit Euler) and of the local/global solver.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Tolerance" label="Tolerance" command="SetTolerance" number_of_elements="1" default_values="1e-10">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>Relative residual (Newton, CG) or relative objective change (local/global) at which the implicit solvers stop (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralStiffness" label="Structural Stiffness" command="SetStructuralStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the structural springs (N/m); the lecture's [i,j]-[i,j+1], [i,j]-[i+1,j], every mesh edge and every line segment.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearStiffness" label="Shear Stiffness" command="SetShearStiffness" number_of_elements="1" default_values="1000">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the shear springs (N/m): [i,j]-[i+1,j+1], [i+1,j]-[i,j+1] of the grid.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendStiffness" label="Bend Stiffness" command="SetBendStiffness" number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Stiffness ks of the bend (flexion) springs (N/m): [i,j]-[i,j+2], [i,j]-[i+2,j] of the grid, across interior edges of a mesh.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="StructuralDamping" label="Structural Damping" command="SetStructuralDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the structural springs (N s/m), along the spring: the lecture's kd (v1-v2).(p1-p2)/|p1-p2| term.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ShearDamping" label="Shear Damping" command="SetShearDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the shear springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="BendDamping" label="Bend Damping" command="SetBendDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Damping kd of the bend springs (N s/m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RestLengthScale" label="Rest Length Scale" command="SetRestLengthScale" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.01" max="100"/>
        <Documentation>Rest length of every spring = its initial length times this factor (dimensionless; below 1 pre-tensions the cloth).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Mass" label="Mass" command="SetMass" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1000000000.0"/>
        <Documentation>Total mass (kg), spread evenly over the grid or by area over a mesh, when the input has no Mass point array. Must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Gravity" label="Gravity" command="SetGravity" number_of_elements="3" default_values="0 0 -9.81">
        <Documentation>Gravitational acceleration (m/s^2).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Wind" label="Wind" command="SetWind" number_of_elements="3" default_values="0 0 0">
        <Documentation>Mean wind velocity (m/s). It acts on triangles only, through the drag and lift coefficients.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDensity" label="Air Density" command="SetAirDensity" number_of_elements="1" default_values="1.2">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air density rho (kg/m^3) in the aerodynamic force.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DragCoefficient" label="Drag Coefficient" command="SetDragCoefficient" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Drag coefficient C_d (dimensionless): per triangle f = 1/2 rho C_d A |u_n| u_n n, u the wind relative to the triangle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LiftCoefficient" label="Lift Coefficient" command="SetLiftCoefficient" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-100" max="100"/>
        <Documentation>Lift coefficient C_l (dimensionless): force perpendicular to the relative wind.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustAmplitude" label="Gust Amplitude" command="SetGustAmplitude" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Relative gust amplitude a: wind(t) = Wind (1 + a sin(2 pi f t)) (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GustFrequency" label="Gust Frequency" command="SetGustFrequency" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Gust frequency f (Hz).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AirDamping" label="Air Damping" command="SetAirDamping" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1000"/>
        <Documentation>Air damping c (1/s): a force -c m v on every vertex.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Thickness" label="Thickness" command="SetThickness" number_of_elements="1" default_values="0.01">
        <DoubleRangeDomain name="range" min="0" max="10"/>
        <Documentation>Collision thickness (m): vertices are kept at least this far from every obstacle.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Friction" label="Friction" command="SetFriction" number_of_elements="1" default_values="0.2">
        <DoubleRangeDomain name="range" min="0" max="100"/>
        <Documentation>Coulomb friction coefficient of all obstacles (dimensionless).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="GroundPlane" label="Ground Plane" command="SetGroundPlane" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a ground plane obstacle through GroundOrigin with normal GroundNormal.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="GroundOrigin" label="Ground Origin" command="SetGroundOrigin" number_of_elements="3" default_values="0 0 -1">
        <Documentation>A point of the ground plane (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GroundNormal" label="Ground Normal" command="SetGroundNormal" number_of_elements="3" default_values="0 0 1">
        <Documentation>Outward normal of the ground plane (normalized by the filter; must not be zero).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Sphere" label="Sphere" command="SetSphere" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Adds a sphere obstacle of center SphereCenter and radius SphereRadius.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SphereCenter" label="Sphere Center" command="SetSphereCenter" number_of_elements="3" default_values="0.5 0.5 -0.5">
        <Documentation>Center of the sphere obstacle (m).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SphereRadius" label="Sphere Radius" command="SetSphereRadius" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1000000"/>
        <Documentation>Radius of the sphere obstacle (m); must be greater than 0 when Sphere is on.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" label="Resolution" command="SetResolution" number_of_elements="2" default_values="20 20">
        <IntRangeDomain name="range" min="2 2" max="10000 10000"/>
        <Documentation>Grid vertices along x and along y (source mode, when Input is empty).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Size" label="Size" command="SetSize" number_of_elements="2" default_values="1 1">
        <DoubleRangeDomain name="range" min="0 0" max="1000000 1000000"/>
        <Documentation>Grid width along x and height along y (m; source mode). Each must be greater than 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Origin" label="Origin" command="SetOrigin" number_of_elements="3" default_values="0 0 0">
        <Documentation>Corner of the grid (m; source mode): the grid spans [Origin, Origin + Size] in x and y at z = Origin[2].</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Pins" label="Pins" command="SetPins" number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None"/>
          <Entry value="1" text="Top Corners"/>
          <Entry value="2" text="Top Edge"/>
        </EnumerationDomain>
        <Documentation>Pinned vertices of the grid (source mode): none, the two corners of the top edge (y = Origin[1] + Size[1]), or the whole top edge. With an input, use a Pinned point array instead.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeForce" label="Compute Force" command="SetComputeForce" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Adds the point array Force (N, 3 components per vertex): the net force of the springs, gravity, wind and air damping at the shown state (contact corrections are not forces). It costs one extra force evaluation per shown frame; turn it off when only the motion is wanted. Changing it keeps the cached frames.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ComputeCellDiagnostics" label="Compute Strain and Energy Density" command="SetComputeCellDiagnostics" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>Adds the cell arrays Strain and EnergyDensity (one value per cell). Triangles: Strain is the signed strain (l - l0) / l0 (dimensionless; positive stretched, negative compressed) of largest magnitude among the springs along the triangle's edges, EnergyDensity (J/m^2) is the springs' elastic energy 1/2 ks (l - l0)^2 spread over the rest area (each spring's energy split between its two vertices, each vertex's share divided by its rest area, summed over the triangle's corners), so EnergyDensity times the rest area, summed over the triangles, is the elastic energy. Line segments: the segment's spring strain and its energy per unit rest length (J/m). They cost one pass over the springs and the cells per shown frame. Changing it keeps the cached frames.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" information_only="1" repeatable="1">
        <TimeStepsInformationHelper/>
        <Documentation>Output times (s): frame k at k * Substeps * TimeStep, k = 0 .. NumberOfFrames.</Documentation>
      </DoubleVectorProperty>
      <IdTypeVectorProperty name="NumberOfStepsTaken" command="GetNumberOfStepsTaken" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Integrator steps taken since the frame cache was last discarded (a request for one more frame adds Substeps).</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="NumberOfCachedFrames" command="GetNumberOfCachedFrames" information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Frames held in the cache (the initial state counts as one).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="Status" command="GetStatus" information_only="1" number_of_elements="1">
        <SimpleStringInformationHelper/>
        <Documentation>"ok", or "diverged at step k (t = ...): cause" once the cached run has diverged.</Documentation>
      </StringVectorProperty>
      <PropertyGroup label="Integrator">
        <Property name="Integrator"/>
        <Property name="TimeStep"/>
        <Property name="Substeps"/>
        <Property name="NumberOfFrames"/>
        <Property name="ImplicitSolver"/>
        <Property name="Iterations"/>
        <Property name="Tolerance"/>
      </PropertyGroup>
      <PropertyGroup label="Springs">
        <Property name="StructuralStiffness"/>
        <Property name="ShearStiffness"/>
        <Property name="BendStiffness"/>
        <Property name="StructuralDamping"/>
        <Property name="ShearDamping"/>
        <Property name="BendDamping"/>
        <Property name="RestLengthScale"/>
      </PropertyGroup>
      <PropertyGroup label="Forces">
        <Property name="Mass"/>
        <Property name="Gravity"/>
        <Property name="Wind"/>
        <Property name="AirDensity"/>
        <Property name="DragCoefficient"/>
        <Property name="LiftCoefficient"/>
        <Property name="GustAmplitude"/>
        <Property name="GustFrequency"/>
        <Property name="AirDamping"/>
      </PropertyGroup>
      <PropertyGroup label="Collisions">
        <Property name="Thickness"/>
        <Property name="Friction"/>
        <Property name="GroundPlane"/>
        <Property name="GroundOrigin"/>
        <Property name="GroundNormal"/>
        <Property name="Sphere"/>
        <Property name="SphereCenter"/>
        <Property name="SphereRadius"/>
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="ComputeForce"/>
        <Property name="ComputeCellDiagnostics"/>
      </PropertyGroup>
      <PropertyGroup label="Grid">
        <Property name="Resolution"/>
        <Property name="Size"/>
        <Property name="Origin"/>
        <Property name="Pins"/>
      </PropertyGroup>
      <OutputPort name="Cloth" index="0"/>
      <OutputPort name="Energy" index="1"/>
      <Hints>
        <ShowInMenu category="AnimKit"/>
        <View type="XYChartView" port="1"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
