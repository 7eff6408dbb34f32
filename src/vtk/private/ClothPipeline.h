// Glue shared by vtkMassSpringCloth and vtkMassSpringClothComparison (internal, not wrapped):
// the filters' settings, the conversion of VTK input (cloth polydata, obstacle meshes) into a
// core cloth::Model, a per-integrator cache of simulated frames, and the conversion of a frame
// and of the energy ledger into VTK output. No numerics here: the simulation, energies, forces,
// strains and energy densities all come from animkit_core (cloth/simulator.h, cloth/diagnostics.h).
#pragma once

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTriangleFilter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cloth/builders.h"
#include "cloth/collision.h"
#include "cloth/diagnostics.h"
#include "cloth/simulator.h"
#include "common/error.h"
#include "vtkAnimKitKeptArrays.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace animkit::vtkglue {

/// Everything that defines a cloth scene and its time stepping (SI units), gathered from a
/// filter's properties.
struct ClothSettings {
  double time_step = 5e-4;   ///< h (s)
  int substeps = 40;         ///< steps per output frame
  int frames = 100;          ///< output frames after the initial state
  int iterations = 10;       ///< Newton / local-global iterations
  double tolerance = 1e-10;  ///< relative residual / objective change
  cloth::ImplicitSolve implicit_solve = cloth::ImplicitSolve::BaraffWitkinCG;
  cloth::SpringSet springs;
  double mass = 1.0;         ///< total mass (kg) when the input has no Mass array
  cloth::ForceField field;
  double thickness = 0.01;   ///< collision thickness (m)
  double friction = 0.2;     ///< Coulomb coefficient
  bool ground = false;
  Vec3 ground_origin{0.0, 0.0, -1.0};
  Vec3 ground_normal{0.0, 0.0, 1.0};
  bool sphere = false;
  Vec3 sphere_center{0.5, 0.5, -0.5};
  double sphere_radius = 0.25;
  int nx = 20, ny = 20;
  double width = 1.0, height = 1.0;
  Vec3 origin{0.0, 0.0, 0.0};
  cloth::GridPins pins = cloth::GridPins::TopCorners;

  /// Length of one output frame, substeps * time_step (s).
  double frame_duration() const { return substeps * time_step; }
};

/// Every setting that changes the simulated frames, as a list of numbers: two scenes give the same
/// frames iff their fingerprints compare equal (a NaN setting never compares equal, so it is always
/// rebuilt and reported). The number of frames is not part of it: it only limits how far a run
/// goes, so changing it keeps the cached frames.
inline std::vector<double> fingerprint(const ClothSettings& s) {
  std::vector<double> f = {s.time_step, static_cast<double>(s.substeps),
                           static_cast<double>(s.iterations),
                           s.tolerance, static_cast<double>(s.implicit_solve),
                           s.springs.structural.ks, s.springs.structural.kd, s.springs.shear.ks,
                           s.springs.shear.kd, s.springs.bend.ks, s.springs.bend.kd,
                           s.springs.rest_length_scale, s.mass,
                           s.field.air_density, s.field.drag_coefficient,
                           s.field.lift_coefficient, s.field.gust_amplitude,
                           s.field.gust_frequency, s.field.air_damping, s.thickness, s.friction,
                           static_cast<double>(s.ground), static_cast<double>(s.sphere),
                           s.sphere_radius, static_cast<double>(s.nx), static_cast<double>(s.ny),
                           s.width, s.height, static_cast<double>(s.pins)};
  for (const Vec3* v : {&s.field.gravity, &s.field.wind, &s.ground_origin, &s.ground_normal,
                        &s.sphere_center, &s.origin})
    f.insert(f.end(), v->data(), v->data() + 3);
  return f;
}

namespace detail {

inline void require_finite(double value, const char* name) {
  require(std::isfinite(value), name, " is not a finite number (got ", value, ")");
}

inline void require_finite(const Vec3& value, const char* name) {
  require(value.allFinite(), name, " (", value.x(), ", ", value.y(), ", ", value.z(),
          ") has a component that is not a finite number");
}

}  // namespace detail

/// Throws animkit::Error naming the first property that is NaN or infinite, or whose value the
/// simulation cannot use (TimeStep or Mass <= 0, zero ground normal). Property names are the
/// filters' public names.
inline void check_settings(const ClothSettings& s) {
  using detail::require_finite;
  require_finite(s.time_step, "TimeStep");
  require(s.time_step > 0.0, "TimeStep must be > 0 s (got ", s.time_step,
          "; negative values are clamped to 0)");
  require_finite(s.tolerance, "Tolerance");
  require_finite(s.springs.structural.ks, "StructuralStiffness");
  require_finite(s.springs.shear.ks, "ShearStiffness");
  require_finite(s.springs.bend.ks, "BendStiffness");
  require_finite(s.springs.structural.kd, "StructuralDamping");
  require_finite(s.springs.shear.kd, "ShearDamping");
  require_finite(s.springs.bend.kd, "BendDamping");
  require_finite(s.springs.rest_length_scale, "RestLengthScale");
  require_finite(s.mass, "Mass");
  require(s.mass > 0.0, "Mass must be > 0 kg (got ", s.mass, "; negative values are clamped to 0)");
  require_finite(s.field.gravity, "Gravity");
  require_finite(s.field.wind, "Wind");
  require_finite(s.field.air_density, "AirDensity");
  require_finite(s.field.drag_coefficient, "DragCoefficient");
  require_finite(s.field.lift_coefficient, "LiftCoefficient");
  require_finite(s.field.gust_amplitude, "GustAmplitude");
  require_finite(s.field.gust_frequency, "GustFrequency");
  require_finite(s.field.air_damping, "AirDamping");
  require_finite(s.thickness, "Thickness");
  require_finite(s.friction, "Friction");
  require_finite(s.ground_origin, "GroundOrigin");
  require_finite(s.ground_normal, "GroundNormal");
  if (s.ground)
    require(s.ground_normal.norm() > 0.0, "GroundNormal must not be the zero vector");
  require_finite(s.sphere_center, "SphereCenter");
  require_finite(s.sphere_radius, "SphereRadius");
  if (s.sphere) require(s.sphere_radius > 0.0, "SphereRadius must be > 0 m when Sphere is on");
  require_finite(s.width, "Size[0]");
  require_finite(s.height, "Size[1]");
  require_finite(s.origin, "Origin");
}

/// How the cloth's output cells are laid out.
enum class ClothKind {
  Grid,       ///< no input: the regular grid (its triangles are the output cells)
  Triangles,  ///< input triangles (the output cells, in input order)
  Lines       ///< input lines, split into 2-point segments: one output cell per spring
};

/// A triangle mesh obstacle as read from port 1.
struct MeshObstacle {
  Points vertices;
  Triangles triangles;
};

/// A scene ready to simulate: the core model and what is needed to turn states into VTK output.
struct ClothScene {
  cloth::Model model;
  ClothKind kind = ClothKind::Grid;
  vtkSmartPointer<vtkCellArray> polys;  ///< output triangles (Grid, Triangles)
  vtkSmartPointer<vtkCellArray> lines;  ///< output segments (Lines)
  vtkSmartPointer<vtkPointData> input_point_data;  ///< passed to the output (filter mode), or null
  std::vector<MeshObstacle> obstacles;
  std::unique_ptr<cloth::ElementDiagnostics> diagnostics;
};

namespace detail {

/// Copies a point array with `components` components and exactly `rows` tuples into `out`
/// (rows by components); throws naming the array when the size or component count is wrong.
inline Eigen::MatrixXd read_point_array(vtkDataArray* array, const char* name, vtkIdType rows,
                                        int components) {
  require(array->GetNumberOfComponents() == components, "input point array '", name, "' has ",
          array->GetNumberOfComponents(), " components, expected ", components);
  require(array->GetNumberOfTuples() == rows, "input point array '", name, "' has ",
          array->GetNumberOfTuples(), " tuples, expected one per point (", rows, ")");
  Eigen::MatrixXd out(rows, components);
  for (vtkIdType i = 0; i < rows; ++i)
    for (int c = 0; c < components; ++c) {
      const double value = array->GetComponent(i, c);
      require(std::isfinite(value), "input point array '", name, "' has a non-finite value at point ",
              i, " (", value, ")");
      out(i, c) = value;
    }
  return out;
}

inline Points read_points(vtkPoints* points) {
  const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
  Points x(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    points->GetPoint(i, p);
    x.row(i) << p[0], p[1], p[2];
  }
  return x;
}

/// Reads the `Mass`, `Velocity` and `Pinned` arrays of the input (when present) into the model.
inline void read_vertex_arrays(vtkPolyData* input, Eigen::VectorXd& mass, Points& velocity,
                               std::vector<int>& pinned) {
  const vtkIdType n = input->GetNumberOfPoints();
  vtkPointData* pd = input->GetPointData();
  if (vtkDataArray* m = pd->GetArray("Mass")) {
    mass = read_point_array(m, "Mass", n, 1).col(0);
    for (vtkIdType i = 0; i < n; ++i)
      require(mass[i] > 0.0, "input point array 'Mass' has a zero or negative mass at point ", i,
              " (", mass[i], " kg); every mass must be > 0");
  }
  if (vtkDataArray* v = pd->GetArray("Velocity")) velocity = read_point_array(v, "Velocity", n, 3);
  if (vtkDataArray* p = pd->GetArray("Pinned")) {
    const Eigen::MatrixXd flags = read_point_array(p, "Pinned", n, 1);
    for (vtkIdType i = 0; i < n; ++i)
      if (flags(i, 0) != 0.0) pinned.push_back(static_cast<int>(i));
  }
}

}  // namespace detail

/// Builds the scene: the grid of `s` when `input` is null, otherwise the cloth of `input`
/// (triangles -> make_from_mesh, lines -> make_line_network, optional point arrays Mass,
/// Velocity, Pinned), and the triangle meshes of `obstacle_inputs`. Throws animkit::Error with a
/// message naming the offending input, cell, array or property.
inline ClothScene build_scene(vtkPolyData* input, const std::vector<vtkPolyData*>& obstacle_inputs,
                              const ClothSettings& s) {
  check_settings(s);
  ClothScene scene;
  if (input == nullptr) {
    cloth::GridSpec spec;
    spec.nx = s.nx;
    spec.ny = s.ny;
    spec.width = s.width;
    spec.height = s.height;
    spec.total_mass = s.mass;
    spec.springs = s.springs;
    spec.pins = s.pins;
    scene.model = cloth::make_grid(spec);
    scene.model.x0.rowwise() += s.origin.transpose();
    scene.kind = ClothKind::Grid;
    scene.polys = vtkSmartPointer<vtkCellArray>::New();
    const Triangles& f = scene.model.triangles;
    scene.polys->AllocateExact(f.rows(), 3 * f.rows());
    for (Eigen::Index t = 0; t < f.rows(); ++t) {
      const vtkIdType ids[3] = {f(t, 0), f(t, 1), f(t, 2)};
      scene.polys->InsertNextCell(3, ids);
    }
  } else {
    const vtkIdType n = input->GetNumberOfPoints();
    require(n > 0, "the input on port 0 has no points");
    const vtkIdType nverts = input->GetNumberOfVerts(), nlines = input->GetNumberOfLines(),
                    npolys = input->GetNumberOfPolys(), nstrips = input->GetNumberOfStrips();
    require(nverts == 0, "the input has ", nverts, " vertex cells (cell 0 is one); only triangles "
            "(cloth) and lines (springs) are accepted");
    require(nstrips == 0, "the input has ", nstrips, " triangle strips (cell ", nverts + nlines + npolys,
            " is one); only triangles and lines are accepted (apply Triangulate first)");
    require(nlines + npolys > 0, "the input on port 0 has no cells (expected triangles or lines)");
    require(nlines == 0 || npolys == 0, "the input mixes ", npolys, " polygons and ", nlines,
            " lines; give either triangles (cloth) or lines (springs)");
    const Points x = detail::read_points(input->GetPoints());
    Eigen::VectorXd mass;
    Points velocity;
    std::vector<int> pinned;
    detail::read_vertex_arrays(input, mass, velocity, pinned);

    if (npolys > 0) {
      Triangles f(npolys, 3);
      auto it = vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
      vtkIdType t = 0;
      for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++t) {
        vtkIdType npts;
        const vtkIdType* ids;
        it->GetCurrentCell(npts, ids);
        require(npts == 3, "input cell ", nverts + nlines + t, " is a polygon with ", npts,
                " points; only triangles and lines are accepted (apply Triangulate first)");
        f.row(t) << static_cast<int>(ids[0]), static_cast<int>(ids[1]), static_cast<int>(ids[2]);
      }
      scene.model = cloth::make_from_mesh(x, f, s.springs, s.mass, mass);
      scene.kind = ClothKind::Triangles;
      scene.polys = vtkSmartPointer<vtkCellArray>::New();
      scene.polys->DeepCopy(input->GetPolys());
    } else {
      std::vector<std::pair<int, int>> segments;
      auto it = vtk::TakeSmartPointer(input->GetLines()->NewIterator());
      vtkIdType c = 0;
      for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++c) {
        vtkIdType npts;
        const vtkIdType* ids;
        it->GetCurrentCell(npts, ids);
        require(npts >= 2, "input cell ", nverts + c, " is a line with ", npts, " point(s)");
        for (vtkIdType k = 0; k + 1 < npts; ++k)
          segments.emplace_back(static_cast<int>(ids[k]), static_cast<int>(ids[k + 1]));
      }
      Eigen::Matrix<int, Eigen::Dynamic, 2> e(static_cast<Eigen::Index>(segments.size()), 2);
      scene.lines = vtkSmartPointer<vtkCellArray>::New();
      scene.lines->AllocateExact(e.rows(), 2 * e.rows());
      for (Eigen::Index k = 0; k < e.rows(); ++k) {
        e(k, 0) = segments[static_cast<std::size_t>(k)].first;
        e(k, 1) = segments[static_cast<std::size_t>(k)].second;
        const vtkIdType ids[2] = {e(k, 0), e(k, 1)};
        scene.lines->InsertNextCell(2, ids);
      }
      scene.model = cloth::make_line_network(x, e, s.springs.structural, s.springs.rest_length_scale,
                                             s.mass, mass);
      scene.kind = ClothKind::Lines;
    }
    if (velocity.rows() == n) scene.model.v0 = velocity;
    scene.model.pinned = std::move(pinned);
    scene.model.validate();
    scene.input_point_data = input->GetPointData();
  }

  for (std::size_t k = 0; k < obstacle_inputs.size(); ++k) {
    vtkPolyData* in = obstacle_inputs[k];
    vtkNew<vtkTriangleFilter> triangulate;
    triangulate->SetInputData(in);
    triangulate->PassVertsOff();
    triangulate->PassLinesOff();
    triangulate->Update();
    vtkPolyData* tri = triangulate->GetOutput();
    require(tri->GetNumberOfPolys() > 0, "obstacle ", k, " (input port 1, connection ", k,
            ") has no triangles (", in->GetNumberOfCells(), " cells, none a polygon or strip)");
    MeshObstacle obstacle;
    obstacle.vertices = detail::read_points(tri->GetPoints());
    obstacle.triangles.resize(tri->GetNumberOfPolys(), 3);
    auto it = vtk::TakeSmartPointer(tri->GetPolys()->NewIterator());
    Eigen::Index t = 0;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++t) {
      vtkIdType npts;
      const vtkIdType* ids;
      it->GetCurrentCell(npts, ids);
      obstacle.triangles.row(t) << static_cast<int>(ids[0]), static_cast<int>(ids[1]),
          static_cast<int>(ids[2]);
    }
    // make_mesh validates the mesh; rethrow naming the obstacle.
    try {
      cloth::make_mesh(obstacle.vertices, obstacle.triangles);
    } catch (const Error& e) {
      fail("obstacle ", k, " (input port 1, connection ", k, "): ", e.what());
    }
    scene.obstacles.push_back(std::move(obstacle));
  }

  scene.diagnostics = std::make_unique<cloth::ElementDiagnostics>(scene.model);
  return scene;
}

/// Adds the ground plane, the sphere and the mesh obstacles of the scene to `set`.
inline void add_obstacles(cloth::CollisionSet& set, const ClothScene& scene, const ClothSettings& s) {
  set.thickness = s.thickness;
  set.friction = s.friction;
  if (s.ground) set.add(cloth::make_plane(s.ground_origin, s.ground_normal.normalized()));
  if (s.sphere) set.add(cloth::make_sphere(s.sphere_center, s.sphere_radius));
  for (const MeshObstacle& o : scene.obstacles) set.add(cloth::make_mesh(o.vertices, o.triangles));
}

/// A cached state: positions x() and velocities v() (#V by 3 each, m and m/s) at time t (s),
/// views of storage of the FrameCache that holds the frame (valid while that cache lives).
struct FrameState {
  const double* values = nullptr;  ///< x then v, column-major
  Eigen::Index rows = 0;           ///< #V
  double t = 0.0;
  Eigen::Map<const Points> x() const { return Eigen::Map<const Points>(values, rows, 3); }
  Eigen::Map<const Points> v() const { return Eigen::Map<const Points>(values + 3 * rows, rows, 3); }
};

/// One output frame: the state and its ledger entry.
struct Frame {
  FrameState state;
  cloth::EnergyRecord energy;
  long iterations = 0;   ///< solver iterations summed over the frame's steps
  double residual = 0.0; ///< largest final residual among the frame's steps
};

/// Append-only storage of cached states: blocks of whole states, each block 2 MiB aligned and a
/// multiple of 2 MiB, marked for transparent huge pages (madvise MADV_HUGEPAGE, Linux), so that a
/// new frame's first touch costs about one page fault per 2 MiB instead of one per 4 KiB. A block
/// holds max(1, min(16 MiB, 8 states) / state) states; the memory is that of the states plus at
/// most one partly filled block. Stored values are copied bit for bit.
class StateArena {
public:
  StateArena() = default;
  StateArena(const StateArena&) = delete;
  StateArena& operator=(const StateArena&) = delete;

  /// Copies `state` (x and v #V by 3) into the arena and returns the view of the copy.
  FrameState store(const cloth::State& state) {
    const std::size_t values = static_cast<std::size_t>(state.x.size());
    require(state.v.rows() == state.x.rows(), "StateArena::store: v has ", state.v.rows(),
            " rows, x has ", state.x.rows());
    const std::size_t bytes = 2 * values * sizeof(double);
    if (blocks_.empty() || used_ + bytes > capacity_) add_block(bytes);
    double* p = reinterpret_cast<double*>(blocks_.back().get() + used_);
    used_ += bytes;
    if (values > 0) {
      std::memcpy(p, state.x.data(), values * sizeof(double));
      std::memcpy(p + values, state.v.data(), values * sizeof(double));
    }
    FrameState view;
    view.values = p;
    view.rows = state.x.rows();
    view.t = state.t;
    return view;
  }

  /// Bytes reserved in blocks.
  std::size_t reserved_bytes() const { return blocks_.size() * capacity_; }

private:
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;
  struct Free {
    void operator()(char* p) const { std::free(p); }
  };

  void add_block(std::size_t bytes) {
    const std::size_t wanted = std::max(bytes, std::min(std::size_t(16) << 20, 8 * bytes));
    const std::size_t size = std::max<std::size_t>(1, (wanted + kHugePage - 1) / kHugePage) * kHugePage;
    if (blocks_.empty() || size > capacity_) capacity_ = size;
    char* p = static_cast<char*>(std::aligned_alloc(kHugePage, capacity_));
    if (p == nullptr) fail("StateArena: cannot allocate ", capacity_, " bytes for cached frames");
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, capacity_, MADV_HUGEPAGE);  // advice only: without huge pages the block still works
#endif
    blocks_.emplace_back(p);
    used_ = 0;
  }

  std::vector<std::unique_ptr<char, Free>> blocks_;
  std::size_t capacity_ = 0;  ///< bytes of each block (the last block's, for the next fill)
  std::size_t used_ = 0;      ///< bytes used in the last block
};

/// The frames of one scene simulated with one integrator: frame k holds the state at
/// t_k = k * substeps * h (stored in a StateArena: no fresh 4 KiB pages per frame). Asking for a frame beyond the last cached one continues from the last
/// cached state (frames are only ever appended); frames before a divergence stay valid.
class FrameCache {
public:
  FrameCache(const ClothScene& scene, const ClothSettings& settings, cloth::IntegratorType type)
      : scene_(&scene), settings_(settings), type_(type) {
    restart();
    store(Frame());
  }
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;

  cloth::IntegratorType type() const { return type_; }
  int last_frame() const { return static_cast<int>(frames_.size()) - 1; }
  const Frame& frame(int k) const { return frames_[static_cast<std::size_t>(k)]; }
  /// Status of the run so far ("ok" or the divergence).
  const cloth::RunStatus& status() const { return status_; }
  bool diverged() const { return status_.diverged; }
  /// Steps taken since construction, replays after an abort included.
  long steps_taken() const { return steps_; }
  const cloth::System& system() const { return sim_->system(); }
  /// Time spent copying states into the cache since construction (s; wall clock, and process
  /// CPU time of all threads).
  double copy_seconds() const { return copy_seconds_; }
  double copy_cpu_seconds() const { return copy_cpu_seconds_; }

  /// Progress callback: (steps done in this call, steps this call needs); returns false to abort.
  using Progress = std::function<bool(long, long)>;

  /// Makes frames 0..k available unless the run diverges first. Returns false when `progress`
  /// asked to stop; the partial frame is then dropped (the next call replays from t = 0 to the
  /// last cached frame before going on).
  bool advance(int k, const Progress& progress) {
    if (k <= last_frame() || status_.diverged) return true;
    const long per_frame = settings_.substeps;
    const long replay = dirty_ ? static_cast<long>(last_frame()) * per_frame : 0;
    const long needed = replay + static_cast<long>(k - last_frame()) * per_frame;
    const long report_every = std::max<long>(1, needed / 200);
    long done = 0;
    auto tick = [&]() {
      ++done;
      ++steps_;
      if (done % report_every == 0 || done == needed) return progress(done, needed);
      return true;
    };
    if (dirty_) {
      restart();
      for (long i = 0; i < replay; ++i) {
        sim_->step();
        if (!tick()) return false;
      }
      dirty_ = false;
    }
    while (last_frame() < k) {
      Frame next;
      for (long i = 0; i < per_frame; ++i) {
        if (!sim_->step()) {
          status_ = sim_->status();
          return true;
        }
        next.iterations += sim_->last_report().iterations;
        next.residual = std::max(next.residual, sim_->last_report().residual);
        if (!tick()) {
          dirty_ = i + 1 < per_frame;
          if (!dirty_) store(std::move(next));
          return false;
        }
      }
      store(std::move(next));
    }
    return true;
  }

private:
  void restart() {
    sim_ = std::make_unique<cloth::Simulator>(scene_->model, settings_.field, type_,
                                              settings_.time_step, options());
    add_obstacles(sim_->collisions(), *scene_, settings_);
  }

  cloth::IntegratorOptions options() const {
    cloth::IntegratorOptions o;
    o.implicit_solve = settings_.implicit_solve;
    o.max_iterations = settings_.iterations;
    o.tolerance = settings_.tolerance;
    return o;
  }

  void store(Frame&& next) {
    const auto wall0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    next.state = arena_.store(sim_->state());
    next.energy = sim_->energy();
    frames_.push_back(std::move(next));
    copy_cpu_seconds_ += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    copy_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }

  const ClothScene* scene_;
  ClothSettings settings_;
  cloth::IntegratorType type_;
  std::unique_ptr<cloth::Simulator> sim_;
  StateArena arena_;  ///< the frames' states (frames_ views them)
  std::vector<Frame> frames_;
  cloth::RunStatus status_;
  long steps_ = 0;
  bool dirty_ = false;
  double copy_seconds_ = 0.0, copy_cpu_seconds_ = 0.0;
};

/// Settings of the scene from a filter's properties (Filter: vtkMassSpringCloth or
/// vtkMassSpringClothComparison, which share these property names; Pins 0 none, 1 top corners,
/// 2 top edge).
template <class Filter>
ClothSettings gather_settings(Filter* f) {
  ClothSettings s;
  s.time_step = f->GetTimeStep();
  s.substeps = f->GetSubsteps();
  s.frames = f->GetNumberOfFrames();
  s.iterations = f->GetIterations();
  s.tolerance = f->GetTolerance();
  s.implicit_solve = static_cast<cloth::ImplicitSolve>(f->GetImplicitSolver());
  s.springs.structural = {f->GetStructuralStiffness(), f->GetStructuralDamping()};
  s.springs.shear = {f->GetShearStiffness(), f->GetShearDamping()};
  s.springs.bend = {f->GetBendStiffness(), f->GetBendDamping()};
  s.springs.rest_length_scale = f->GetRestLengthScale();
  s.mass = f->GetMass();
  s.field.gravity = Vec3(f->GetGravity());
  s.field.wind = Vec3(f->GetWind());
  s.field.air_density = f->GetAirDensity();
  s.field.drag_coefficient = f->GetDragCoefficient();
  s.field.lift_coefficient = f->GetLiftCoefficient();
  s.field.gust_amplitude = f->GetGustAmplitude();
  s.field.gust_frequency = f->GetGustFrequency();
  s.field.air_damping = f->GetAirDamping();
  s.thickness = f->GetThickness();
  s.friction = f->GetFriction();
  s.ground = f->GetGroundPlane() != 0;
  s.ground_origin = Vec3(f->GetGroundOrigin());
  s.ground_normal = Vec3(f->GetGroundNormal());
  s.sphere = f->GetSphere() != 0;
  s.sphere_center = Vec3(f->GetSphereCenter());
  s.sphere_radius = f->GetSphereRadius();
  s.nx = f->GetResolution()[0];
  s.ny = f->GetResolution()[1];
  s.width = f->GetSize()[0];
  s.height = f->GetSize()[1];
  s.origin = Vec3(f->GetOrigin());
  switch (f->GetPins()) {
    case 0: s.pins = cloth::GridPins::None; break;
    case 2: s.pins = cloth::GridPins::TopEdge; break;
    default: s.pins = cloth::GridPins::TopCorners; break;
  }
  return s;
}

/// Advertises TIME_STEPS t_k = k * duration (k = 0..frames) and TIME_RANGE on `info`, or removes
/// them when the duration is not a positive finite number.
inline void advertise_times(vtkInformation* info, double duration, int frames) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    info->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    info->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    return;
  }
  std::vector<double> times(static_cast<std::size_t>(frames) + 1);
  for (int k = 0; k <= frames; ++k) times[static_cast<std::size_t>(k)] = k * duration;
  info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(),
            static_cast<int>(times.size()));
  const double range[2] = {times.front(), times.back()};
  info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
}

/// Asks every connection of the first `ports` input ports for the whole data set (piece 0 of 1):
/// the simulation needs all of the cloth and of the obstacles on the piece that runs it. The
/// requested time is not passed upstream: the inputs are the static initial cloth and obstacles,
/// so a time-dependent input is read at its default (first) time and does not restart the
/// simulation at every frame.
inline void request_whole_inputs(vtkInformationVector** inputVector, int ports) {
  for (int port = 0; port < ports; ++port)
    for (int i = 0; i < inputVector[port]->GetNumberOfInformationObjects(); ++i) {
      vtkInformation* in = inputVector[port]->GetInformationObject(i);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      in->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
}

/// Time of the request that made the filter run: the UPDATE_TIME_STEP of the output port named by
/// the request's vtkExecutive::FROM_OUTPUT_PORT (the port a consumer updated), else of the first
/// output port that has one, else 0. Both outputs are then computed for that time and stamped with
/// it (DATA_TIME_STEP): the other port's own, possibly older, request is not used, and when that
/// port next updates for another time the executive sees the data's time differ and runs again.
/// (Taking port 0's time for a request on port 1 gave the energy table of the wrong frame, which
/// the executive then kept, since it remembers the requested time as served.)
inline double requested_time(vtkInformation* request, vtkInformationVector* outputVector) {
  const int ports = outputVector->GetNumberOfInformationObjects();
  if (request != nullptr && request->Has(vtkExecutive::FROM_OUTPUT_PORT())) {
    const int from = request->Get(vtkExecutive::FROM_OUTPUT_PORT());
    if (from >= 0 && from < ports) {
      vtkInformation* info = outputVector->GetInformationObject(from);
      return info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                 ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                 : 0.0;
    }
  }
  for (int port = 0; port < ports; ++port) {
    vtkInformation* info = outputVector->GetInformationObject(port);
    if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
      return info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  return 0.0;
}

/// True when the request on output port 0 is for a piece other than 0.
inline bool is_secondary_piece(vtkInformationVector* outputVector) {
  vtkInformation* info = outputVector->GetInformationObject(0);
  return info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
         info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0;
}

/// Index of the output frame shown at time t: the last frame k in [0, frames] with
/// k * duration <= t (up to a relative 1e-9 of a frame, so that requests for exact frame times
/// land on their frame).
inline int frame_at(double t, double duration, int frames) {
  if (!(t > 0.0) || !(duration > 0.0)) return 0;
  const double k = std::floor(t / duration + 1e-9);
  return static_cast<int>(std::min<double>(k, frames));
}

inline void add_field_string(vtkFieldData* fd, const char* name, const std::string& value) {
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

/// Which optional arrays the cloth output carries (the filters' ComputeForce and
/// ComputeCellDiagnostics properties).
struct OutputArrays {
  bool force = true;             ///< point array Force (one extra force evaluation per output)
  bool cell_diagnostics = true;  ///< cell arrays Strain and EnergyDensity
};

/// Builds the cloth output of one scene, frame after frame, without allocating once warmed up:
/// it keeps the points, the point arrays and the cell arrays between outputs and overwrites them
/// in place when nobody else holds them (reference count 1: the executive has released the
/// previous output and no consumer kept a reference); an array still held elsewhere (a shallow
/// copy downstream, a cached time step, a Python reference) is left untouched and replaced by a
/// new one, so data handed out earlier never changes under its holder (vtkAnimKitKeptArrays.h). The cells are the scene's
/// cell arrays, shared by reference (the topology is constant). Force is evaluated into a kept
/// #V by 3 scratch and the diagnostics into kept vectors, then copied into VTK's interleaved
/// (array of structures) layout. Call reset() when the scene changes.
class ClothOutput {
public:
  /// Fills `out` with the cloth of `scene` in the state of `frame`: points, cells, point arrays
  /// Velocity (m/s), Force (N: springs, gravity, wind and air damping at that state; contact
  /// corrections are not forces; when arrays.force), Pinned (1 = pinned), cell arrays Strain and
  /// EnergyDensity (per triangle, J/m^2, or per segment, J/m; see cloth::ElementDiagnostics; when
  /// arrays.cell_diagnostics), the input's other point arrays, and field data Status, Frame,
  /// Time (s) and StepsTaken.
  void fill(vtkPolyData* out, const ClothScene& scene, const cloth::System& system,
            const Frame& frame, int frame_index, const std::string& status, long steps_taken,
            const OutputArrays& arrays = {}) {
    const FrameState& st = frame.state;
    const Eigen::Map<const Points> x = st.x(), v = st.v();
    const Eigen::Index n = x.rows();

    vtkPoints* points = vtkAnimKitKeptArrays::WritablePoints(points_, VTK_DOUBLE, nullptr, n);
    copy_rows(x, vtkDoubleArray::SafeDownCast(points->GetData()));
    out->SetPoints(points);
    if (scene.polys) out->SetPolys(scene.polys);
    if (scene.lines) out->SetLines(scene.lines);

    vtkPointData* pd = out->GetPointData();
    if (scene.input_point_data) pd->PassData(scene.input_point_data);
    copy_rows(v, vtkAnimKitKeptArrays::Writable(velocity_, "Velocity", 3, n));
    pd->AddArray(velocity_);
    if (arrays.force) {
      force_scratch_.resize(n, 3);
      system.forces(st.t, x, v, force_scratch_);
      copy_rows(force_scratch_, vtkAnimKitKeptArrays::Writable(force_, "Force", 3, n));
      pd->AddArray(force_);
    }
    if (!pinned_ || pinned_->GetReferenceCount() != 1 || pinned_->GetNumberOfTuples() != n) {
      pinned_ = vtkSmartPointer<vtkUnsignedCharArray>::New();
      pinned_->SetName("Pinned");
      pinned_->SetNumberOfTuples(n);
      pinned_->FillValue(0);
      for (int p : scene.model.pinned) pinned_->SetValue(p, 1);
    }
    pd->AddArray(pinned_);

    if (arrays.cell_diagnostics) {
      if (scene.kind == ClothKind::Lines)
        scene.diagnostics->springs(x, strain_scratch_, density_scratch_);
      else
        scene.diagnostics->triangles(x, strain_scratch_, density_scratch_, diagnostics_work_);
      vtkCellData* cd = out->GetCellData();
      copy_values(strain_scratch_, vtkAnimKitKeptArrays::Writable(strain_, "Strain", 1, strain_scratch_.size()));
      copy_values(density_scratch_, vtkAnimKitKeptArrays::Writable(density_, "EnergyDensity", 1, density_scratch_.size()));
      cd->AddArray(strain_);
      cd->AddArray(density_);
    }

    vtkFieldData* fd = out->GetFieldData();
    add_field_string(fd, "Status", status);
    vtkNew<vtkIntArray> index;
    index->SetName("Frame");
    index->InsertNextValue(frame_index);
    fd->AddArray(index);
    vtkNew<vtkDoubleArray> time;
    time->SetName("Time");
    time->InsertNextValue(st.t);
    fd->AddArray(time);
    vtkNew<vtkLongLongArray> steps;
    steps->SetName("StepsTaken");
    steps->InsertNextValue(steps_taken);
    fd->AddArray(steps);
  }

  /// Drops the kept arrays (the next fill allocates new ones).
  void reset() { *this = ClothOutput(); }

private:
  // Row i of m (#V by 3, column-major) to tuple i of `a` (interleaved); marks `a` modified.
  static void copy_rows(Eigen::Ref<const Points> m, vtkDoubleArray* a) {
    const Eigen::Index n = m.rows();
    double* p = a->GetPointer(0);
    const double* c0 = m.col(0).data();
    const double* c1 = m.col(1).data();
    const double* c2 = m.col(2).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      p[3 * i] = c0[i];
      p[3 * i + 1] = c1[i];
      p[3 * i + 2] = c2[i];
    }
    a->Modified();
  }

  static void copy_values(const Eigen::VectorXd& v, vtkDoubleArray* a) {
    std::copy(v.data(), v.data() + v.size(), a->GetPointer(0));
    a->Modified();
  }

  vtkSmartPointer<vtkPoints> points_;
  vtkSmartPointer<vtkDoubleArray> velocity_, force_, strain_, density_;
  vtkSmartPointer<vtkUnsignedCharArray> pinned_;
  Points force_scratch_;
  Eigen::VectorXd strain_scratch_, density_scratch_;
  cloth::ElementDiagnostics::Workspace diagnostics_work_;
};

/// Fills `out` with the cloth of `scene` in the state of `frame` (every array; see
/// ClothOutput::fill), in new arrays.
inline void fill_cloth(vtkPolyData* out, const ClothScene& scene, const cloth::System& system,
                       const Frame& frame, int frame_index, const std::string& status,
                       long steps_taken) {
  ClothOutput().fill(out, scene, system, frame, frame_index, status, steps_taken);
}

/// Names of the energy table's columns, in order (the filters' public output). ContactWork and
/// PinWork are cloth::EnergyRecord::contact_work and pin_work (J, accumulated since t = 0), and
/// Total = Kinetic + potentials + Dissipated - WindWork - ContactWork - PinWork.
inline const std::vector<std::string>& energy_columns() {
  static const std::vector<std::string> names = {
      "Time",          "Kinetic",     "StructuralPotential", "ShearPotential", "BendPotential",
      "GravityPotential", "WindWork", "ContactWork",         "PinWork",        "Dissipated",
      "Total",         "RelativeDrift", "MaxStrain",         "Iterations",     "Residual"};
  return names;
}

/// Index of the Iterations column in energy_columns().
constexpr std::size_t kIterationsColumn = 13;

/// Value of column `c` (an index into energy_columns()) for `frame`.
inline double energy_value(const Frame& frame, std::size_t c) {
  const cloth::EnergyRecord& e = frame.energy;
  switch (c) {
    case 0: return e.time;
    case 1: return e.kinetic;
    case 2: return e.spring[0];
    case 3: return e.spring[1];
    case 4: return e.spring[2];
    case 5: return e.gravity;
    case 6: return e.wind_work;
    case 7: return e.contact_work;
    case 8: return e.pin_work;
    case 9: return e.dissipated;
    case 10: return e.total;
    case 11: return e.relative_drift;
    case 12: return e.max_strain;
    case kIterationsColumn: return static_cast<double>(frame.iterations);
    default: return frame.residual;
  }
}

/// Appends one column per energy quantity to `table` for frames 0..last of `cache` (J, s; column
/// names energy_columns() followed by `suffix`), padded with NaN up to `rows` rows. With an empty
/// suffix `Iterations` is an integer column; with a suffix every column is double (NaN-padded).
inline void add_energy_columns(vtkTable* table, const FrameCache& cache, int last, int rows,
                               const std::string& suffix, bool with_time) {
  const auto& names = energy_columns();
  for (std::size_t c = with_time ? 0 : 1; c < names.size(); ++c) {
    const std::string name = names[c] + suffix;
    if (c == kIterationsColumn && suffix.empty()) {
      vtkNew<vtkIntArray> a;
      a->SetName(name.c_str());
      a->SetNumberOfTuples(rows);
      for (int k = 0; k < rows; ++k)
        a->SetValue(k, k <= last ? static_cast<int>(cache.frame(k).iterations) : 0);
      table->AddColumn(a);
      continue;
    }
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfTuples(rows);
    for (int k = 0; k < rows; ++k)
      a->SetValue(k, k <= last ? energy_value(cache.frame(k), c)
                               : std::numeric_limits<double>::quiet_NaN());
    table->AddColumn(a);
  }
}

}  // namespace animkit::vtkglue
