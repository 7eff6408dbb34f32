// Forces, potentials and power terms of a mass-spring System (see cloth/forces.h).
//
// Spring forces (forces(), spring_forces()) go through spring runs (cloth/kernels_runs.h): the
// constructor groups the springs into runs whose two end indices both step by one (on a grid
// almost all springs), cut by a fixed partition of the vertices into parts (2 from
// kParallelVertices vertices on, else 1) and into tiles of 256 vertices, and copies their rest
// lengths, ks and kd into run order (refresh_springs() copies them again). Per part, in parallel,
// tile by tile: the forces of the vertices up to the tile's reach start at their external force
// (gravity, air damping, the gather of one third of each incident triangle's wind force), then
// the tile's runs add f1 = c d to one end and -c d to the other, four springs per vector
// iteration (AVX-512 or AVX2) with contiguous loads and stores in each column,
// c = -[ks (l - l0) + kd (dv.d)/l] / l (d = p1 - p2, l = |d|, dv = v1 - v2; c = 0 for a
// zero-length spring), and the tile's loose springs (not in a run) one at a time; then one
// thread adds the springs that cross a part boundary. Every sum has a fixed order for any number
// of threads: forces are bitwise identical for 1, 2, ... threads. The integrators run their
// update in the same parallel region (kernels::SystemAccess::forces_then): a tile's vertices
// right after the tile (their forces are complete and no later spring reads them), those the
// crossing springs touch after the crossing pass. One parallel region and one barrier per
// evaluation.
//
// The per-vertex gather kernel (the previous layout, kept for external_forces() and as the tests'
// reference): per spring the coefficient c_s into a per-thread buffer, then per vertex the sum
// of c_s (x_i - x_j) over its incident springs in increasing spring order (CSR incidence).
// Per-thread buffers are thread_local, grown when a larger system is seen, so the methods stay
// const and thread-safe and do not allocate once warmed up.
// Scalar reductions (potentials, powers, strain) use a fixed partition into at most kMaxBlocks
// blocks that depends only on the problem size, summed block by block in order: also bitwise
// independent of the thread count.
#include "cloth/forces.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "cloth/block_reduce.h"
#include "common/error.h"

namespace animkit::cloth {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Loops over fewer items than this run on the calling thread (a parallel region costs more).
constexpr Eigen::Index kParallelMin = 1024;
// The force passes go parallel from these sizes on: a parallel region costs a few microseconds,
// and a 32 x 32 cloth grid (1024 vertices, 5700 springs) measured slower on two threads than on
// one with the threshold at 1024 (48 against 54 ns per vertex and step).
constexpr Eigen::Index kParallelSprings = 8192;
constexpr Eigen::Index kParallelVertices = 2048;
using detail::block_reduce;
using detail::SumCombine;

// Column pointers of a #V by 3 matrix (inner stride 1, any outer stride).
struct Cols {
  const double* c[3];
  explicit Cols(const PointsCRef& m) {
    for (int d = 0; d < 3; ++d) c[d] = m.data() + d * m.outerStride();
  }
  Vec3 row(Eigen::Index i) const { return Vec3(c[0][i], c[1][i], c[2][i]); }
};

// Aerodynamic force on one triangle (corners xa, xb, xc, velocities va, vb, vc) in wind w (m/s).
// u = w - (va + vb + vc)/3 is the air velocity relative to the triangle, n its unit normal, A its
// area, u_n = u.n. Flat-plate model (the pressure acts along the normal; drag and lift are its
// parts along and across the flow):
//   drag  f_d = 1/2 rho C_d A |u_n| u_n n                     (= -1/2 rho C_d A |v_n| v_n with
//                                                              v_n the normal cloth velocity
//                                                              relative to the air)
//   lift  f_l = 1/2 rho C_l A u_n (|u| n - (u_n/|u|) u)       (perpendicular to u, magnitude
//                                                              1/2 rho C_l A |u|^2 cos(a) sin(a)
//                                                              with a the angle between u and n)
// Both are independent of the triangle's orientation (n -> -n). A degenerate triangle gets none.
Vec3 triangle_wind(const ForceField& field, const Vec3& w, const Vec3& xa, const Vec3& xb,
                   const Vec3& xc, const Vec3& va, const Vec3& vb, const Vec3& vc) {
  const Vec3 cross = (xb - xa).cross(xc - xa);
  const double twice_area = cross.norm();
  if (!(twice_area > 0.0)) return Vec3::Zero();
  const Vec3 n = cross / twice_area;
  const Vec3 u = w - (va + vb + vc) / 3.0;
  const double un = u.dot(n);
  const double speed = u.norm();
  const double q = 0.25 * field.air_density * twice_area;  // 1/2 rho A
  Vec3 f = (q * field.drag_coefficient * std::abs(un) * un) * n;
  if (speed > 0.0 && field.lift_coefficient != 0.0) {
    f += (q * field.lift_coefficient * un) * (speed * n - (un / speed) * u);
  }
  return f;
}

bool wind_active(const Model& model, const ForceField& field) {
  return model.triangles.rows() > 0 &&
         (field.drag_coefficient != 0.0 || field.lift_coefficient != 0.0) &&
         field.air_density != 0.0;
}

}  // namespace

Vec3 ForceField::wind_at(double t) const {
  // Gusts: w(t) = wind (1 + gust_amplitude sin(2 pi gust_frequency t)).
  if (gust_amplitude == 0.0 || gust_frequency == 0.0) return wind;
  return wind * (1.0 + gust_amplitude * std::sin(2.0 * kPi * gust_frequency * t));
}

System::System(const Model& model, const ForceField& field) : model_(&model), field_(field) {
  model.validate();
  require(field.gravity.allFinite(), "ForceField: gravity (", field.gravity.transpose(),
          ") must be finite");
  require(field.wind.allFinite(), "ForceField: wind (", field.wind.transpose(), ") must be finite");
  require(std::isfinite(field.air_density) && field.air_density >= 0.0,
          "ForceField: air_density = ", field.air_density, " must be finite and >= 0");
  require(std::isfinite(field.drag_coefficient) && field.drag_coefficient >= 0.0,
          "ForceField: drag_coefficient = ", field.drag_coefficient, " must be finite and >= 0");
  require(std::isfinite(field.lift_coefficient), "ForceField: lift_coefficient = ",
          field.lift_coefficient, " must be finite");
  require(std::isfinite(field.gust_amplitude), "ForceField: gust_amplitude = ",
          field.gust_amplitude, " must be finite");
  require(std::isfinite(field.gust_frequency) && field.gust_frequency >= 0.0,
          "ForceField: gust_frequency = ", field.gust_frequency, " must be finite and >= 0");
  require(std::isfinite(field.air_damping) && field.air_damping >= 0.0,
          "ForceField: air_damping = ", field.air_damping, " must be finite and >= 0");

  const int nv = model.num_vertices();
  pinned_mask_ = model.pinned_mask();
  inv_mass_.resize(nv);
  for (int i = 0; i < nv; ++i) inv_mass_[i] = pinned_mask_[static_cast<std::size_t>(i)] ? 0.0 : 1.0 / model.mass[i];

  // Vertex-to-spring CSR, entries of each vertex in increasing spring order.
  const Springs& sp = model.springs;
  const std::size_t ns = sp.size();
  spring_offsets_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    ++spring_offsets_[static_cast<std::size_t>(sp.a[s]) + 1];
    ++spring_offsets_[static_cast<std::size_t>(sp.b[s]) + 1];
  }
  for (int i = 0; i < nv; ++i) spring_offsets_[i + 1] += spring_offsets_[i];
  spring_index_.resize(2 * ns);
  spring_other_.resize(2 * ns);
  std::vector<int> fill(spring_offsets_.begin(), spring_offsets_.end() - 1);
  for (std::size_t s = 0; s < ns; ++s) {
    const int ends[2] = {sp.a[s], sp.b[s]};
    for (int e = 0; e < 2; ++e) {
      const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(ends[e])]++);
      spring_index_[k] = static_cast<int>(s);
      spring_other_[k] = ends[1 - e];
    }
  }

  // Spring runs, in two vertex parts from kParallelVertices vertices on.
  plan_ = kernels::plan_springs(sp, nv, nv >= kParallelVertices ? 2 : 1);

  // Vertex-to-triangle CSR.
  const Eigen::Index nf = model.triangles.rows();
  triangle_offsets_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) ++triangle_offsets_[static_cast<std::size_t>(model.triangles(f, c)) + 1];
  }
  for (int i = 0; i < nv; ++i) triangle_offsets_[i + 1] += triangle_offsets_[i];
  triangle_list_.resize(static_cast<std::size_t>(3 * nf));
  fill.assign(triangle_offsets_.begin(), triangle_offsets_.end() - 1);
  for (Eigen::Index f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      triangle_list_[static_cast<std::size_t>(fill[static_cast<std::size_t>(model.triangles(f, c))]++)] =
          static_cast<int>(f);
    }
  }
}

namespace {

// Per-thread pass-1 buffer of at least n doubles (grown, never shrunk).
double* scratch(std::vector<double>& buffer, std::size_t n) {
  if (buffer.size() < n) buffer.resize(n);
  return buffer.data();
}

thread_local std::vector<double> t_spring_coefficients;
thread_local std::vector<double> t_triangle_forces;

// Everything the force kernel needs from a System.
struct ForceArgs {
  const Model* model;
  const ForceField* field;
  const int* offsets;
  const int* index;
  const int* other;
  const int* tri_offsets;
  const int* tri_list;
};

template <bool kSprings, bool kExternal>
void evaluate_forces(const ForceArgs& g, double t, PointsCRef x, PointsCRef v, PointsRef f) {
  const Eigen::Index nv = x.rows();
  require(v.rows() == nv && f.rows() == nv && x.cols() == 3 && v.cols() == 3 && f.cols() == 3,
          "System: x, v and f must each be ", nv, " by 3 (v is ", v.rows(), " by ", v.cols(),
          ", f is ", f.rows(), " by ", f.cols(), ")");
  const Cols X(x), V(v);
  double* F[3];
  for (int d = 0; d < 3; ++d) F[d] = f.data() + d * f.outerStride();

  // Pass 1a: spring coefficients c_s.
  const Springs& sp = g.model->springs;
  const auto ns = static_cast<Eigen::Index>(sp.size());
  double* coef = kSprings ? scratch(t_spring_coefficients, sp.size()) : nullptr;
  if constexpr (kSprings) {
    const int* sa = sp.a.data();
    const int* sb = sp.b.data();
    const double* rest = sp.rest_length.data();
    const double* ks = sp.ks.data();
    const double* kd = sp.kd.data();
#pragma omp parallel for schedule(static) if (ns >= kParallelSprings)
    for (Eigen::Index s = 0; s < ns; ++s) {
      const int a = sa[s], b = sb[s];
      const double dx = X.c[0][a] - X.c[0][b], dy = X.c[1][a] - X.c[1][b],
                   dz = X.c[2][a] - X.c[2][b];
      const double len2 = dx * dx + dy * dy + dz * dz;
      if (!(len2 > 0.0)) {
        coef[s] = 0.0;  // zero-length spring: direction undefined, no force
        continue;
      }
      const double len = std::sqrt(len2);
      const double inv = 1.0 / len;
      const double rate = (V.c[0][a] - V.c[0][b]) * dx + (V.c[1][a] - V.c[1][b]) * dy +
                          (V.c[2][a] - V.c[2][b]) * dz;
      // f1 = -[ks (|d| - l0) + kd (dv.d)/|d|] d/|d| = coef * d
      coef[s] = -(ks[s] * (len - rest[s]) + kd[s] * rate * inv) * inv;
    }
  }

  // Pass 1b: triangle wind forces.
  const bool wind = kExternal && wind_active(*g.model, *g.field);
  const Triangles& tris = g.model->triangles;
  const Eigen::Index nf = tris.rows();
  double* tri_force = wind ? scratch(t_triangle_forces, static_cast<std::size_t>(3 * nf)) : nullptr;
  if (wind) {
    const Vec3 w = g.field->wind_at(t);
#pragma omp parallel for schedule(static) if (nf >= kParallelVertices)
    for (Eigen::Index tf = 0; tf < nf; ++tf) {
      const int a = tris(tf, 0), b = tris(tf, 1), c = tris(tf, 2);
      const Vec3 ft = triangle_wind(*g.field, w, X.row(a), X.row(b), X.row(c), V.row(a), V.row(b),
                                    V.row(c)) /
                      3.0;
      for (int d = 0; d < 3; ++d) tri_force[3 * tf + d] = ft[d];
    }
  }

  // Pass 2: per-vertex gather.
  const double* mass = g.model->mass.data();
  const Vec3 gravity = g.field->gravity;
  const double c_air = g.field->air_damping;
#pragma omp parallel for schedule(static) if (nv >= kParallelVertices)
  for (Eigen::Index i = 0; i < nv; ++i) {
    const double xi = X.c[0][i], yi = X.c[1][i], zi = X.c[2][i];
    double fx = 0.0, fy = 0.0, fz = 0.0;
    if constexpr (kSprings) {
      const int end = g.offsets[i + 1];
      for (int k = g.offsets[i]; k < end; ++k) {
        const int j = g.other[k];
        const double c = coef[g.index[k]];
        fx += c * (xi - X.c[0][j]);
        fy += c * (yi - X.c[1][j]);
        fz += c * (zi - X.c[2][j]);
      }
    }
    if constexpr (kExternal) {
      const double m = mass[i];
      fx += m * gravity[0] - c_air * m * V.c[0][i];
      fy += m * gravity[1] - c_air * m * V.c[1][i];
      fz += m * gravity[2] - c_air * m * V.c[2][i];
      if (wind) {
        for (int k = g.tri_offsets[i]; k < g.tri_offsets[i + 1]; ++k) {
          const double* ft = tri_force + 3 * static_cast<Eigen::Index>(g.tri_list[k]);
          fx += ft[0];
          fy += ft[1];
          fz += ft[2];
        }
      }
    }
    F[0][i] = fx;
    F[1][i] = fy;
    F[2][i] = fz;
  }
}

}  // namespace

namespace {

#if defined(__x86_64__) && defined(__GNUC__)
#define ANIMKIT_START_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ANIMKIT_START_CLONES
#endif

// f_i = m_i g - c m_i v_i for i in [begin, end) (no wind), column by column; AVX2 (no FMA) and
// baseline versions with the same IEEE operations.
ANIMKIT_START_CLONES void start_gravity(int begin, int end, const double* mass, const double* g,
                                        double c_air, const double* const* V, double* const* F) {
  for (int d = 0; d < 3; ++d) {
    const double gd = g[d];
    const double* __restrict vd = V[d];
    double* __restrict fd = F[d];
#pragma omp simd
    for (int i = begin; i < end; ++i) {
      const double m = mass[i];
      fd[i] = m * gd - c_air * m * vd[i];
    }
  }
}

// Triangle wind forces (one third of each triangle's force, 3 per triangle) into a per-thread
// buffer; null when there is no wind.
const double* triangle_wind_pass(const Model& model, const ForceField& field, double t,
                                 PointsCRef x, PointsCRef v) {
  if (!wind_active(model, field)) return nullptr;
  const Cols X(x), V(v);
  const Triangles& tris = model.triangles;
  const Eigen::Index nf = tris.rows();
  double* tri_force = scratch(t_triangle_forces, static_cast<std::size_t>(3 * nf));
  const Vec3 w = field.wind_at(t);
#pragma omp parallel for schedule(static) if (nf >= kParallelVertices)
  for (Eigen::Index tf = 0; tf < nf; ++tf) {
    const int a = tris(tf, 0), b = tris(tf, 1), c = tris(tf, 2);
    const Vec3 ft =
        triangle_wind(field, w, X.row(a), X.row(b), X.row(c), V.row(a), V.row(b), V.row(c)) / 3.0;
    for (int d = 0; d < 3; ++d) tri_force[3 * tf + d] = ft[d];
  }
  return tri_force;
}

}  // namespace

void System::run_forces(double t, PointsCRef x, PointsCRef v, PointsRef f, bool external,
                        void (*update)(void*, int, int), void* ctx) const {
  // Per part (in parallel), tile by tile: start the forces f_i = external force of vertex i
  // (m g - c m v_i + wind gather) or 0 up to the tile's reach, add the tile's runs and loose
  // springs in plan order, update the tile's vertices but those the crossing springs touch; then,
  // on one thread, the springs across the part boundaries and the update of the vertices they
  // touch. Fixed order: thread-count independent. One parallel region, one barrier.
  const Eigen::Index nv = x.rows();
  require(v.rows() == nv && f.rows() == nv && x.cols() == 3 && v.cols() == 3 && f.cols() == 3 &&
              nv == num_vertices(),
          "System: x, v and f must each be ", num_vertices(), " by 3 (x is ", x.rows(), " by ",
          x.cols(), ", v is ", v.rows(), " by ", v.cols(), ", f is ", f.rows(), " by ", f.cols(),
          ")");
  require(model_->springs.size() == plan_.springs, "System: the model has ",
          model_->springs.size(), " springs, the System was built with ", plan_.springs,
          " (build a new System after adding or removing springs)");
  const double* tri_force = external ? triangle_wind_pass(*model_, field_, t, x, v) : nullptr;
  kernels::Columns3 X, V;
  kernels::MutColumns3 F;
  for (int d = 0; d < 3; ++d) {
    X.c[d] = x.data() + d * x.outerStride();
    V.c[d] = v.data() + d * v.outerStride();
    F.c[d] = f.data() + d * f.outerStride();
  }
  const Springs& sp = model_->springs;
  const kernels::SpringPlan& plan = plan_;
  const kernels::ParamPointers run_params = kernels::pointers(plan.run_params);
  const kernels::ParamPointers loose_params = kernels::pointers(plan.loose_params);
  const double* mass = model_->mass.data();
  const Vec3 gravity = field_.gravity;
  const double c_air = field_.air_damping;
  const int* tri_offsets = triangle_offsets_.data();
  const int* tri_list = triangle_list_.data();
  // Forces of vertices [begin, end) start at their external force (or 0).
  auto start = [&](int begin, int end) {
    if (external && tri_force == nullptr) {
      start_gravity(begin, end, mass, gravity.data(), c_air, V.c, F.c);
    } else if (external) {
      for (int i = begin; i < end; ++i) {
        const double m = mass[i];
        double fx = m * gravity[0] - c_air * m * V.c[0][i];
        double fy = m * gravity[1] - c_air * m * V.c[1][i];
        double fz = m * gravity[2] - c_air * m * V.c[2][i];
        for (int k = tri_offsets[i]; k < tri_offsets[i + 1]; ++k) {
          const double* ft = tri_force + 3 * static_cast<Eigen::Index>(tri_list[k]);
          fx += ft[0];
          fy += ft[1];
          fz += ft[2];
        }
        F.c[0][i] = fx;
        F.c[1][i] = fy;
        F.c[2][i] = fz;
      }
    } else {
      for (int d = 0; d < 3; ++d) std::fill(F.c[d] + begin, F.c[d] + end, 0.0);
    }
  };
  // Runs [r0, r1) and loose springs [q0, q1) of the plan.
  auto springs = [&](int r0, int r1, int q0, int q1) {
    kernels::add_run_forces(plan.runs.data() + r0, r1 - r0, run_params, X, V, F);
    const kernels::ParamPointers lp{loose_params.rest + q0, loose_params.ks + q0,
                                    loose_params.kd + q0};
    kernels::add_loose_forces(plan.loose.data() + q0, q1 - q0, lp, sp, X, V, F);
  };
  auto sweep = [&](int p) {
    const auto ps = static_cast<std::size_t>(p);
    int started = plan.part_begin[ps];
    const int defer_begin = plan.defer_begin[ps], defer_end = plan.defer_end[ps];
    for (int tile = plan.part_tiles[ps]; tile < plan.part_tiles[ps + 1]; ++tile) {
      const auto ts = static_cast<std::size_t>(tile);
      const int reach = plan.tile_reach[ts];
      if (reach > started) {
        start(started, reach);
        started = reach;
      }
      springs(plan.tile_runs[ts], plan.tile_runs[ts + 1], plan.tile_loose[ts], plan.tile_loose[ts + 1]);
      if (update != nullptr) {
        const int begin = plan.tile_begin[ts], end = plan.tile_begin[ts + 1];
        if (begin < std::min(end, defer_begin)) update(ctx, begin, std::min(end, defer_begin));
        if (std::max(begin, defer_end) < end) update(ctx, std::max(begin, defer_end), end);
      }
    }
  };
  const int parts = plan.parts;
  auto crossing = [&] {
    const auto c = static_cast<std::size_t>(parts);
    springs(plan.run_offsets[c], plan.run_offsets[c + 1], plan.loose_offsets[c],
            plan.loose_offsets[c + 1]);
    if (update == nullptr) return;
    for (int p = 0; p < parts; ++p) {
      const auto ps = static_cast<std::size_t>(p);
      if (plan.defer_begin[ps] < plan.defer_end[ps]) update(ctx, plan.defer_begin[ps], plan.defer_end[ps]);
    }
  };
  if (parts == 1) {
    sweep(0);
    crossing();
    return;
  }
#pragma omp parallel num_threads(std::min(parts, omp_get_max_threads()))
  {
#pragma omp for schedule(static)
    for (int p = 0; p < parts; ++p) sweep(p);
#pragma omp single nowait
    crossing();
  }
}

void System::refresh_springs() { kernels::refresh_parameters(plan_, model_->springs); }

void System::forces(double t, PointsCRef x, PointsCRef v, PointsRef f) const {
  run_forces(t, x, v, f, true, nullptr, nullptr);
}

void System::spring_forces(PointsCRef x, PointsCRef v, PointsRef f) const {
  run_forces(0.0, x, v, f, false, nullptr, nullptr);
}

void System::external_forces(double t, PointsCRef x, PointsCRef v, PointsRef f) const {
  const ForceArgs g{model_,           &field_, spring_offsets_.data(), spring_index_.data(),
                    spring_other_.data(), triangle_offsets_.data(), triangle_list_.data()};
  evaluate_forces<false, true>(g, t, x, v, f);
}

namespace kernels {

void SystemAccess::forces_then(const System& system, double t, PointsCRef x, PointsCRef v,
                               PointsRef f, void (*update)(void*, int, int), void* ctx) {
  system.run_forces(t, x, v, f, true, update, ctx);
}

void SystemAccess::gather_forces(const System& system, double t, PointsCRef x, PointsCRef v,
                                 PointsRef f, bool external) {
  const ForceArgs g{system.model_, &system.field_, system.spring_offsets_.data(),
                    system.spring_index_.data(), system.spring_other_.data(),
                    system.triangle_offsets_.data(), system.triangle_list_.data()};
  if (external) {
    evaluate_forces<true, true>(g, t, x, v, f);
  } else {
    evaluate_forces<true, false>(g, t, x, v, f);
  }
}

const SpringPlan& SystemAccess::plan(const System& system) { return system.plan_; }

}  // namespace kernels

Potentials System::potentials(PointsCRef x) const {
  const Springs& sp = model_->springs;
  const Cols X(x);
  const auto spring = block_reduce<kSpringTypeCount>(
      static_cast<Eigen::Index>(sp.size()), {0.0, 0.0, 0.0},
      [&](Eigen::Index s, std::array<double, kSpringTypeCount>& acc) {
        const Vec3 d = X.row(sp.a[s]) - X.row(sp.b[s]);
        const double stretch = d.norm() - sp.rest_length[s];
        acc[static_cast<std::size_t>(sp.type[s])] += 0.5 * sp.ks[s] * stretch * stretch;
      },
      SumCombine{});
  const double* mass = model_->mass.data();
  const Vec3 g = field_.gravity;
  const auto grav = block_reduce<1>(
      x.rows(), {0.0},
      [&](Eigen::Index i, std::array<double, 1>& acc) {
        acc[0] -= mass[i] * (g[0] * X.c[0][i] + g[1] * X.c[1][i] + g[2] * X.c[2][i]);
      },
      SumCombine{});
  Potentials p;
  p.spring = spring;
  p.gravity = grav[0];
  return p;
}

double System::dissipation_rate(PointsCRef x, PointsCRef v) const {
  // Spring damping dissipates kd ((v1 - v2).n)^2 per spring (n = (p1 - p2)/|p1 - p2|), air damping
  // c m |v|^2 per vertex: minus the power of the damping forces.
  const Springs& sp = model_->springs;
  const Cols X(x), V(v);
  const auto springs = block_reduce<1>(
      static_cast<Eigen::Index>(sp.size()), {0.0},
      [&](Eigen::Index s, std::array<double, 1>& acc) {
        if (sp.kd[s] == 0.0) return;
        const Vec3 d = X.row(sp.a[s]) - X.row(sp.b[s]);
        const double len2 = d.squaredNorm();
        if (!(len2 > 0.0)) return;
        const double rate = (V.row(sp.a[s]) - V.row(sp.b[s])).dot(d);
        acc[0] += sp.kd[s] * rate * rate / len2;
      },
      SumCombine{});
  double air = 0.0;
  if (field_.air_damping != 0.0) {
    const double* mass = model_->mass.data();
    air = block_reduce<1>(
        v.rows(), {0.0},
        [&](Eigen::Index i, std::array<double, 1>& acc) { acc[0] += mass[i] * V.row(i).squaredNorm(); },
        SumCombine{})[0];
    air *= field_.air_damping;
  }
  return springs[0] + air;
}

double System::wind_power(double t, PointsCRef x, PointsCRef v) const {
  // Sum over triangles of F_tri . (va + vb + vc)/3: each corner receives F_tri / 3.
  if (!wind_active(*model_, field_)) return 0.0;
  const Triangles& tris = model_->triangles;
  const Cols X(x), V(v);
  const Vec3 w = field_.wind_at(t);
  return block_reduce<1>(
      tris.rows(), {0.0},
      [&](Eigen::Index f, std::array<double, 1>& acc) {
        const int a = tris(f, 0), b = tris(f, 1), c = tris(f, 2);
        const Vec3 va = V.row(a), vb = V.row(b), vc = V.row(c);
        const Vec3 ft = triangle_wind(field_, w, X.row(a), X.row(b), X.row(c), va, vb, vc);
        acc[0] += ft.dot(va + vb + vc) / 3.0;
      },
      SumCombine{})[0];
}

double System::max_strain(PointsCRef x) const {
  // acc[0]: largest strain so far, acc[1]: number of non-finite strains (then the result is NaN).
  const Springs& sp = model_->springs;
  const Cols X(x);
  const auto r = block_reduce<2>(
      static_cast<Eigen::Index>(sp.size()), {0.0, 0.0},
      [&](Eigen::Index s, std::array<double, 2>& acc) {
        const double l0 = sp.rest_length[s];
        if (!(l0 > 0.0)) return;
        const double strain = std::abs((X.row(sp.a[s]) - X.row(sp.b[s])).norm() - l0) / l0;
        if (std::isnan(strain)) {
          acc[1] += 1.0;
        } else if (strain > acc[0]) {
          acc[0] = strain;
        }
      },
      [](std::array<double, 2>& total, const std::array<double, 2>& part) {
        total[0] = std::max(total[0], part[0]);
        total[1] += part[1];
      });
  return r[1] > 0.0 ? std::numeric_limits<double>::quiet_NaN() : r[0];
}

Vec3 System::vertex_force(double t, PointsCRef x, PointsCRef v, int i) const {
  // The terms of evaluate_forces for one vertex: springs through the CSR incidence (the
  // spring's own end order, d = x_i - x_j), then m g - c m v_i and the incident triangles' wind.
  const Springs& sp = model_->springs;
  const Cols X(x), V(v);
  const Vec3 xi = X.row(i), vi = V.row(i);
  Vec3 f = Vec3::Zero();
  const Incidence inc = incident_springs(i);
  for (int k = 0; k < inc.count; ++k) {
    const auto s = static_cast<std::size_t>(inc.spring[k]);
    const Vec3 d = xi - X.row(inc.other[k]);
    const double len2 = d.squaredNorm();
    if (!(len2 > 0.0)) continue;  // zero-length spring: no force
    const double len = std::sqrt(len2);
    const double rate = (vi - V.row(inc.other[k])).dot(d);
    f -= ((sp.ks[s] * (len - sp.rest_length[s]) + sp.kd[s] * rate / len) / len) * d;
  }
  const double m = model_->mass[i];
  f += m * field_.gravity - field_.air_damping * m * vi;
  if (wind_active(*model_, field_)) {
    const Triangles& tris = model_->triangles;
    const Vec3 w = field_.wind_at(t);
    for (int k = triangle_offsets_[static_cast<std::size_t>(i)];
         k < triangle_offsets_[static_cast<std::size_t>(i) + 1]; ++k) {
      const int a = tris(triangle_list_[static_cast<std::size_t>(k)], 0),
                b = tris(triangle_list_[static_cast<std::size_t>(k)], 1),
                c = tris(triangle_list_[static_cast<std::size_t>(k)], 2);
      f += triangle_wind(field_, w, X.row(a), X.row(b), X.row(c), V.row(a), V.row(b), V.row(c)) /
           3.0;
    }
  }
  return f;
}

void System::strains(PointsCRef x, Eigen::VectorXd& strain) const {
  const Springs& sp = model_->springs;
  const auto ns = static_cast<Eigen::Index>(sp.size());
  if (strain.size() != ns) strain.resize(ns);
  const Cols X(x);
#pragma omp parallel for schedule(static) if (ns >= kParallelMin)
  for (Eigen::Index s = 0; s < ns; ++s) {
    const double l0 = sp.rest_length[s];
    strain[s] = l0 > 0.0 ? ((X.row(sp.a[s]) - X.row(sp.b[s])).norm() - l0) / l0 : 0.0;
  }
}

}  // namespace animkit::cloth
