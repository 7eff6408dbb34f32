// Local/global implicit Euler of Liu, Bargteil, O'Brien and Kavan 2013 (see cloth/local_global.h).
//
// Data layout: the free vertices are numbered 0..#F-1; per-vertex work arrays are #F by 3
// row-major (the three coordinates of a vertex side by side). The local step writes w_s = ks d_s
// per spring (three #S arrays; AVX-512 or scalar kernel, the same numbers), the right-hand side is
// then gathered per free vertex through a vertex-to-spring incidence list (CSR over the free
// vertices, increasing spring order): no races, a fixed order of every sum. The Cholesky factor
// and its triangular solves are SparseLLT3's (cloth/sparse_llt3.h): one pass over the factor
// serves x, y and z, the elimination tree's two halves run in parallel, and nothing is allocated.

#include "cloth/local_global.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "cloth/sparse_llt3.h"
#include "common/cpu_features.h"
#include "common/error.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ANIMKIT_LOCAL_AVX512 1
#else
#define ANIMKIT_LOCAL_AVX512 0
#endif

namespace animkit::cloth {

namespace {

using RowPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using SparseMatrix = Eigen::SparseMatrix<double>;

// Loops over fewer items than this stay on the calling thread.
constexpr Eigen::Index kParallelMin = 2048;

// Global-step factorization (see benchmarks/local_global_bench.cpp, BM_CurtainGlobalSolve, for the
// measured alternatives): nested dissection where CHOLMOD is available (the fewest nonzeros of L
// on cloth grids and a tree that splits in two), CHOLMOD's supernodal numeric factorization, and
// the solves on two halves of the elimination tree (fixed, so results do not depend on threads).
constexpr int kGroups = 2;

// Springs per block of the local step's parallel loop.
constexpr int kSpringBlock = 512;

// 64-bit hash combination (splitmix64 finalizer of the running value xor the new word).
std::uint64_t mix(std::uint64_t h, std::uint64_t word) {
  std::uint64_t z = h ^ (word + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Hash of everything the global matrix depends on besides h and the air damping.
std::uint64_t matrix_hash(const Model& model) {
  std::uint64_t h = 0x12345678ULL;
  for (Eigen::Index i = 0; i < model.mass.size(); ++i) h = mix(h, bits(model.mass[i]));
  const Springs& sp = model.springs;
  for (std::size_t s = 0; s < sp.size(); ++s) {
    h = mix(h, (static_cast<std::uint64_t>(static_cast<std::uint32_t>(sp.a[s])) << 32) |
                   static_cast<std::uint32_t>(sp.b[s]));
    h = mix(h, bits(sp.ks[s]));
  }
  for (int p : model.pinned) h = mix(h, static_cast<std::uint64_t>(p));
  return h;
}

// Local step of springs s0..s1-1 (Liu et al. 2013, eq. (12)): d_s = r_s p / |p|, p = x_a - x_b (or
// (r_s, 0, 0) when |p| = 0), stored premultiplied by ks as w_s = ks d_s (#S each of wx, wy, wz);
// returns sum_s 1/2 ks (|p| - r_s)^2 over the range.
struct SpringData {
  const int* a;
  const int* b;
  const double* ks;
  const double* rest;
  const double* x;  // #V by 3 row-major
  double* wx;
  double* wy;
  double* wz;
};

// Scalar kernel (any CPU).
double project_scalar(const SpringData& p, int s0, int s1) {
  double e = 0.0;
  for (int s = s0; s < s1; ++s) {
    const double* xa = p.x + 3 * static_cast<std::ptrdiff_t>(p.a[s]);
    const double* xb = p.x + 3 * static_cast<std::ptrdiff_t>(p.b[s]);
    const double dx = xa[0] - xb[0], dy = xa[1] - xb[1], dz = xa[2] - xb[2];
    const double l2 = dx * dx + dy * dy + dz * dz;
    const double len = std::sqrt(l2);
    const bool apart = l2 > 0.0;
    const double scale = apart ? p.rest[s] / len : 0.0;
    p.wx[s] = p.ks[s] * (apart ? scale * dx : p.rest[s]);
    p.wy[s] = p.ks[s] * (scale * dy);
    p.wz[s] = p.ks[s] * (scale * dz);
    const double stretch = len - p.rest[s];
    e += 0.5 * p.ks[s] * (stretch * stretch);
  }
  return e;
}

#if ANIMKIT_LOCAL_AVX512
// x[index[l]] for the 8 lanes (the masked form: the plain one reads an undefined source register,
// which GCC 12 reports as uninitialized).
__attribute__((target("avx512f"))) inline __m512d gather(__m256i index, const double* x) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), static_cast<__mmask8>(0xff), index, x, 8);
}

// AVX-512 kernel: 8 springs per register, their ends by gathers; the same IEEE operations in the
// same order as the scalar kernel (explicit multiplies and adds, compiled without contraction into
// FMA, which AVX-512 has; the division only in the lanes with |p| > 0), so w is the same bitwise.
// The energy is summed per lane and then over the lanes (another association than the scalar
// kernel's, like OpenMP's reduction).
__attribute__((target("avx512f"), optimize("fp-contract=off"))) double project_avx512(const SpringData& p, int s0,
                                                                                       int s1) {
  const __m256i three = _mm256_set1_epi32(3), one = _mm256_set1_epi32(1), two = _mm256_set1_epi32(2);
  const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
  __m512d e = zero;
  int s = s0;
  for (; s + 8 <= s1; s += 8) {
    const __m256i ia = _mm256_mullo_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p.a + s)), three);
    const __m256i ib = _mm256_mullo_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p.b + s)), three);
    const __m512d dx = _mm512_sub_pd(gather(ia, p.x), gather(ib, p.x));
    const __m512d dy = _mm512_sub_pd(gather(_mm256_add_epi32(ia, one), p.x), gather(_mm256_add_epi32(ib, one), p.x));
    const __m512d dz = _mm512_sub_pd(gather(_mm256_add_epi32(ia, two), p.x), gather(_mm256_add_epi32(ib, two), p.x));
    const __m512d l2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __m512d len = _mm512_mask_sqrt_pd(zero, static_cast<__mmask8>(0xff), l2);
    const __mmask8 apart = _mm512_cmp_pd_mask(l2, zero, _CMP_GT_OQ);
    const __m512d rest = _mm512_loadu_pd(p.rest + s), ks = _mm512_loadu_pd(p.ks + s);
    const __m512d scale = _mm512_maskz_div_pd(apart, rest, len);
    _mm512_storeu_pd(p.wx + s, _mm512_mul_pd(ks, _mm512_mask_blend_pd(apart, rest, _mm512_mul_pd(scale, dx))));
    _mm512_storeu_pd(p.wy + s, _mm512_mul_pd(ks, _mm512_mul_pd(scale, dy)));
    _mm512_storeu_pd(p.wz + s, _mm512_mul_pd(ks, _mm512_mul_pd(scale, dz)));
    const __m512d stretch = _mm512_sub_pd(len, rest);
    e = _mm512_add_pd(e, _mm512_mul_pd(_mm512_mul_pd(half, ks), _mm512_mul_pd(stretch, stretch)));
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, e);
  return ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7])) +
         project_scalar(p, s, s1);
}
#endif

// The kernel for this CPU (AVX-512 where the CPU has it), or the scalar one when `scalar`.
using ProjectKernel = double (*)(const SpringData&, int, int);
ProjectKernel project_kernel(bool scalar) {
#if ANIMKIT_LOCAL_AVX512
  static const bool avx512 = cpu_allows(CpuFeature::Avx512f);
  if (avx512 && !scalar) return project_avx512;
#endif
  (void)scalar;
  return project_scalar;
}

}  // namespace

struct LocalGlobalIntegrator::Impl {
  IntegratorOptions options;
  bool scalar_kernel = false;  // the scalar local-step kernel even where AVX-512 exists

  // What the factorization was made for.
  bool valid = false;
  const Model* model = nullptr;
  Eigen::Index nv = -1;
  std::size_t ns = 0, npins = 0;
  double h = 0.0, c = 0.0;
  std::uint64_t hash = 0;
  long factorizations = 0;

  // Free-vertex numbering and incidence (CSR over free vertices).
  std::vector<int> free_index;     // #V: index among the free vertices, -1 if pinned
  std::vector<int> free_vertices;  // #F: vertex of each free index
  std::vector<int> inc_offsets;    // #F + 1
  std::vector<int> inc_spring;     // spring of each incidence
  std::vector<double> inc_sign;    // +1 if the vertex is the spring's a, -1 if its b
  std::vector<int> inc_pinned;     // the other end if it is pinned, else -1


  // Factorization of M + h~^2 L (free vertices).
  SparseLLT3 llt;

  // Work arrays.
  Points fext_full;           // #V by 3: external forces from System
  RowPoints x, y;             // #V by 3 current iterate and inertial target
  RowPoints fext, rhs, work;  // #F by 3
  RowPoints base;             // #F by 3: m y + h~^2 (f_ext + sum_{s to pinned j} ks x_j), per step
  RowPoints fdamp;            // #S by 3: explicit spring damping forces
  std::vector<double> wx, wy, wz;  // #S each: ks d_s of the last local step
  std::vector<double> objectives;

  void build(const System& system, double step, double damping);
  bool current(const System& system, double step, double damping) const;
  void prepare_base(double h2);
  double local_step();
  double gather(double h2);
  void solve();
};

bool LocalGlobalIntegrator::Impl::current(const System& system, double step, double damping) const {
  const Model& m = system.model();
  return valid && model == &m && nv == m.num_vertices() && ns == m.springs.size() &&
         npins == m.pinned.size() && h == step && c == damping && hash == matrix_hash(m);
}

void LocalGlobalIntegrator::Impl::build(const System& system, double step, double damping) {
  const Model& m = system.model();
  const auto& mask = system.pinned_mask();
  const Springs& sp = m.springs;
  model = &m;
  nv = m.num_vertices();
  ns = sp.size();
  npins = m.pinned.size();
  h = step;
  c = damping;
  hash = matrix_hash(m);

  free_index.assign(static_cast<std::size_t>(nv), -1);
  free_vertices.clear();
  for (int i = 0; i < nv; ++i) {
    if (!mask[static_cast<std::size_t>(i)]) {
      free_index[static_cast<std::size_t>(i)] = static_cast<int>(free_vertices.size());
      free_vertices.push_back(i);
    }
  }
  const int nf = static_cast<int>(free_vertices.size());

  inc_offsets.assign(static_cast<std::size_t>(nf) + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    for (int v : {sp.a[s], sp.b[s]}) {
      const int f = free_index[static_cast<std::size_t>(v)];
      if (f >= 0) ++inc_offsets[static_cast<std::size_t>(f) + 1];
    }
  }
  for (int f = 0; f < nf; ++f) inc_offsets[f + 1] += inc_offsets[f];
  const auto ninc = static_cast<std::size_t>(inc_offsets[static_cast<std::size_t>(nf)]);
  inc_spring.resize(ninc);
  inc_sign.resize(ninc);
  inc_pinned.resize(ninc);
  std::vector<int> fill(inc_offsets.begin(), inc_offsets.end() - 1);
  for (std::size_t s = 0; s < ns; ++s) {
    const int ends[2] = {sp.a[s], sp.b[s]};
    for (int e = 0; e < 2; ++e) {
      const int f = free_index[static_cast<std::size_t>(ends[e])];
      if (f < 0) continue;
      const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(f)]++);
      const int other = ends[1 - e];
      inc_spring[k] = static_cast<int>(s);
      inc_sign[k] = e == 0 ? 1.0 : -1.0;
      inc_pinned[k] = mask[static_cast<std::size_t>(other)] ? other : -1;
    }
  }

  // M + h~^2 L over the free vertices, h~^2 = h^2 / (1 + c h).
  const double h2 = step * step / (1.0 + damping * step);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(nf) + 4 * ns);
  for (int f = 0; f < nf; ++f) triplets.emplace_back(f, f, m.mass[free_vertices[static_cast<std::size_t>(f)]]);
  for (std::size_t s = 0; s < ns; ++s) {
    const int fa = free_index[static_cast<std::size_t>(sp.a[s])];
    const int fb = free_index[static_cast<std::size_t>(sp.b[s])];
    const double k = h2 * sp.ks[s];
    if (fa >= 0) triplets.emplace_back(fa, fa, k);
    if (fb >= 0) triplets.emplace_back(fb, fb, k);
    if (fa >= 0 && fb >= 0) {
      triplets.emplace_back(fa, fb, -k);
      triplets.emplace_back(fb, fa, -k);
    }
  }
  if (nf > 0) {
    SparseMatrix A(nf, nf);
    A.setFromTriplets(triplets.begin(), triplets.end());
    try {
      llt.compute(A, default_ordering(), default_factorizer(), kGroups);
    } catch (const Error&) {
      fail("LocalGlobal: Cholesky factorization of M + h^2 L failed (h = ", step,
           "); masses must be > 0 and stiffnesses >= 0");
    }
  }

  fext_full.resize(nv, 3);
  x.resize(nv, 3);
  y.resize(nv, 3);
  fext.resize(nf, 3);
  rhs.resize(nf, 3);
  base.resize(nf, 3);
  work.resize(nf, 3);
  fdamp.resize(static_cast<Eigen::Index>(ns), 3);
  wx.resize(ns);
  wy.resize(ns);
  wz.resize(ns);
  objectives.reserve(static_cast<std::size_t>(options.max_iterations) + 1);
  valid = true;
  ++factorizations;
}

void LocalGlobalIntegrator::Impl::prepare_base(double h2) {
  // The part of the right-hand side that is fixed during a step: m_i y_i + h~^2 (f_ext,i +
  // sum_{s to pinned j} ks x_j), the pinned x_j at their positions at t + h.
  const Springs& sp = model->springs;
  const auto nf = static_cast<Eigen::Index>(free_vertices.size());
  const double* mass = model->mass.data();
#pragma omp parallel for schedule(static) if (nf >= kParallelMin)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int i = free_vertices[static_cast<std::size_t>(f)];
    double px = 0.0, py = 0.0, pz = 0.0;
    for (int k = inc_offsets[static_cast<std::size_t>(f)]; k < inc_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
      const int j = inc_pinned[static_cast<std::size_t>(k)];
      if (j >= 0) {
        const double ks = sp.ks[static_cast<std::size_t>(inc_spring[static_cast<std::size_t>(k)])];
        px += ks * x(j, 0);
        py += ks * x(j, 1);
        pz += ks * x(j, 2);
      }
    }
    const double m = mass[i];
    base(f, 0) = m * y(i, 0) + h2 * (fext(f, 0) + px);
    base(f, 1) = m * y(i, 1) + h2 * (fext(f, 1) + py);
    base(f, 2) = m * y(i, 2) + h2 * (fext(f, 2) + pz);
  }
}

double LocalGlobalIntegrator::Impl::local_step() {
  // w_s = ks d_s for every spring (project_* kernels) and the spring energy E(x) at the same x.
  const Springs& sp = model->springs;
  const SpringData data{sp.a.data(), sp.b.data(), sp.ks.data(), sp.rest_length.data(), x.data(),
                        wx.data(),   wy.data(),   wz.data()};
  const ProjectKernel kernel = project_kernel(scalar_kernel);
  const int n = static_cast<int>(ns);
  const int blocks = (n + kSpringBlock - 1) / kSpringBlock;
  double e = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : e) if (n >= kParallelMin)
  for (int k = 0; k < blocks; ++k) e += kernel(data, k * kSpringBlock, std::min(n, (k + 1) * kSpringBlock));
  return e;
}

double LocalGlobalIntegrator::Impl::gather(double h2) {
  // rhs_i = base_i + h~^2 sum_s sign w_s (w_s = ks d_s: the same product as sign ks d_s), and the
  // inertial and external terms of g at the current x: 1/2 m |x - y|^2 - h~^2 f_ext . x.
  const auto nf = static_cast<Eigen::Index>(free_vertices.size());
  const double* mass = model->mass.data();
  const int* offsets = inc_offsets.data();
  const int* spring = inc_spring.data();
  const double* sign = inc_sign.data();
  const double *px = wx.data(), *py = wy.data(), *pz = wz.data();
  double g = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : g) if (nf >= kParallelMin)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int i = free_vertices[static_cast<std::size_t>(f)];
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (int k = offsets[f]; k < offsets[f + 1]; ++k) {
      const int s = spring[k];
      sx += sign[k] * px[s];
      sy += sign[k] * py[s];
      sz += sign[k] * pz[s];
    }
    rhs(f, 0) = base(f, 0) + h2 * sx;
    rhs(f, 1) = base(f, 1) + h2 * sy;
    rhs(f, 2) = base(f, 2) + h2 * sz;
    const double m = mass[i];
    const double dx = x(i, 0) - y(i, 0), dy = x(i, 1) - y(i, 1), dz = x(i, 2) - y(i, 2);
    g += 0.5 * m * (dx * dx + dy * dy + dz * dz) -
         h2 * (fext(f, 0) * x(i, 0) + fext(f, 1) * x(i, 1) + fext(f, 2) * x(i, 2));
  }
  return g;
}

void LocalGlobalIntegrator::Impl::solve() {
  // x_free = (M + h~^2 L)^-1 rhs, the three columns at once.
  const auto nf = static_cast<Eigen::Index>(free_vertices.size());
  if (nf == 0) return;
  llt.solve(rhs.data(), work.data());
  for (Eigen::Index f = 0; f < nf; ++f) x.row(free_vertices[static_cast<std::size_t>(f)]) = work.row(f);
}

LocalGlobalIntegrator::LocalGlobalIntegrator(const IntegratorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  require(options.max_iterations >= 1, "LocalGlobal: max_iterations = ", options.max_iterations,
          " must be >= 1");
  require(std::isfinite(options.tolerance) && options.tolerance >= 0.0,
          "LocalGlobal: tolerance = ", options.tolerance, " must be finite and >= 0");
  impl_->options = options;
}

LocalGlobalIntegrator::~LocalGlobalIntegrator() = default;

void LocalGlobalIntegrator::invalidate() { impl_->valid = false; }

const std::vector<double>& LocalGlobalIntegrator::objectives() const { return impl_->objectives; }

long LocalGlobalIntegrator::factorizations() const { return impl_->factorizations; }

void LocalGlobalIntegrator::set_scalar_kernel(bool scalar) { impl_->scalar_kernel = scalar; }

bool LocalGlobalIntegrator::prepare(const System& system, double h) {
  require(std::isfinite(h) && h > 0.0, "LocalGlobal: time step h = ", h, " must be > 0");
  const double c = system.field().air_damping;
  if (impl_->current(system, h, c)) return false;
  impl_->build(system, h, c);
  return true;
}

StepReport LocalGlobalIntegrator::step(const System& system, State& state, double h) {
  const int nv = system.num_vertices();
  require(state.x.rows() == nv && state.v.rows() == nv, "LocalGlobal: state must have ", nv,
          " rows (x has ", state.x.rows(), ", v has ", state.v.rows(), ")");
  prepare(system, h);
  Impl& p = *impl_;
  const Model& model = system.model();
  const Springs& sp = model.springs;
  const double t = state.t;
  const double c = system.field().air_damping;
  const double shrink = 1.0 / (1.0 + c * h);
  const double h2 = h * h * shrink;

  // External forces f(x_n, v_n, t) without elastic spring forces and without air damping (which
  // is implicit), plus the explicit spring damping forces -kd ((v1 - v2).u) u.
  system.external_forces(t, state.x, state.v, p.fext_full);
  bool damped = false;
  for (double kd : sp.kd) {
    if (kd != 0.0) {
      damped = true;
      break;
    }
  }
  const auto ns = static_cast<Eigen::Index>(p.ns);
  if (damped) {
#pragma omp parallel for schedule(static) if (ns >= kParallelMin)
    for (Eigen::Index s = 0; s < ns; ++s) {
      const int a = sp.a[static_cast<std::size_t>(s)], b = sp.b[static_cast<std::size_t>(s)];
      const Vec3 dd = state.x.row(a) - state.x.row(b);
      const double l2 = dd.squaredNorm();
      Vec3 f = Vec3::Zero();
      if (l2 > 0.0) {
        const Vec3 u = dd / std::sqrt(l2);
        const Vec3 w = state.v.row(a) - state.v.row(b);
        f = -sp.kd[static_cast<std::size_t>(s)] * w.dot(u) * u;
      }
      p.fdamp.row(s) = f.transpose();
    }
  }
  const auto nf = static_cast<Eigen::Index>(p.free_vertices.size());
  const double* mass = model.mass.data();
#pragma omp parallel for schedule(static) if (nf >= kParallelMin)
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int i = p.free_vertices[static_cast<std::size_t>(f)];
    Vec3 fe = p.fext_full.row(i).transpose() + c * mass[i] * state.v.row(i).transpose();
    if (damped) {
      for (int k = p.inc_offsets[static_cast<std::size_t>(f)]; k < p.inc_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
        fe += p.inc_sign[static_cast<std::size_t>(k)] *
              p.fdamp.row(p.inc_spring[static_cast<std::size_t>(k)]).transpose();
      }
    }
    p.fext.row(f) = fe.transpose();
  }

  // Inertial target y = x_n + h v_n / (1 + c h); initial guess x = y, pinned vertices at x_pin(t+h).
  for (int i = 0; i < nv; ++i) {
    for (int d = 0; d < 3; ++d) p.y(i, d) = state.x(i, d) + shrink * h * state.v(i, d);
  }
  p.x = p.y;
  for (std::size_t k = 0; k < model.pinned.size(); ++k) {
    p.x.row(model.pinned[k]) = model.pin_position(k, t + h).transpose();
  }

  StepReport report;
  report.converged = false;
  report.stop_reason = "max iterations";
  p.objectives.clear();
  p.prepare_base(h2);
  double energy = p.local_step();
  const double g0 = p.gather(h2) + h2 * energy;
  p.objectives.push_back(g0);
  double g = g0, change = 0.0;
  for (int it = 1; it <= p.options.max_iterations; ++it) {
    p.solve();
    energy = p.local_step();
    const double gk = p.gather(h2) + h2 * energy;
    p.objectives.push_back(gk);
    const double total = g0 - gk;
    change = total != 0.0 ? std::abs(g - gk) / std::abs(total) : 0.0;
    g = gk;
    report.iterations = it;
    if (p.options.tolerance > 0.0 && change <= p.options.tolerance) {
      report.stop_reason = "tolerance";
      report.converged = true;
      break;
    }
  }
  report.objective = g;
  report.residual = change;

  const double inv_h = 1.0 / h;
  for (int i = 0; i < nv; ++i) {
    for (int d = 0; d < 3; ++d) {
      state.v(i, d) = (p.x(i, d) - state.x(i, d)) * inv_h;
      state.x(i, d) = p.x(i, d);
    }
  }
  state.t = t + h;
  apply_pins(system, state.t, state);
  return report;
}

std::unique_ptr<Integrator> make_local_global(const IntegratorOptions& options) {
  return std::make_unique<LocalGlobalIntegrator>(options);
}

}  // namespace animkit::cloth
