// The ledger pass (see cloth/ledger.h): spring sweep over the System's spring runs and vertex sweep,
// an AVX-512 kernel (compile-time target attribute, chosen at run time as kernels_runs.cpp does)
// and a scalar kernel with the System methods' arithmetic.
#include "cloth/ledger.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/cpu_features.h"
#include "common/error.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define ANIMKIT_LEDGER_X86 1
#endif

namespace animkit::cloth {

namespace {

// Chunks of the spring sweep hold at least this many springs, vertex chunks this many vertices.
constexpr int kChunkSprings = 4096;
constexpr int kChunkVertices = 2048;

// Accumulators of one chunk of the spring sweep.
struct SpringAcc {
  double energy[kSpringTypeCount] = {0.0, 0.0, 0.0};
  double dissipation = 0.0;  // sum kd ((v1-v2).d)^2 / |d|^2
  double strain = 0.0;       // largest non-NaN strain
  double nan_strains = 0.0;  // number of NaN strains
};

// Accumulators of one chunk of the vertex sweep.
// A non-finite entry of x or v makes the gravity sum (m > 0: m g.x is +-inf or NaN, also where
// g has a zero component, 0 inf = NaN) or the kinetic sum non-finite; the converse fails only on
// overflow, so finite sums prove a finite state and non-finite ones are checked entry by entry.
struct VertexAcc {
  double gravity = 0.0;     // -sum m g.x
  double kinetic2 = 0.0;    // sum m |v|^2
};

// Column pointers of #V by 3 arrays.
struct Cols {
  const double* c[3];
  explicit Cols(PointsCRef p) {
    for (int d = 0; d < 3; ++d) c[d] = p.data() + d * p.outerStride();
  }
};

// One spring a-b with rest length l0, 1/2 ks = half_ks, damping kd and type `type`: the System
// methods' arithmetic (potentials, dissipation_rate, max_strain), folded into acc.
inline void spring_scalar(const Cols& X, const Cols& V, int a, int b, double l0, double half_ks,
                          double kd, int type, SpringAcc& acc) {
  const double dx = X.c[0][a] - X.c[0][b], dy = X.c[1][a] - X.c[1][b], dz = X.c[2][a] - X.c[2][b];
  const double len2 = dx * dx + dy * dy + dz * dz;
  const double len = std::sqrt(len2);
  const double stretch = len - l0;
  acc.energy[type] += half_ks * stretch * stretch;
  if (kd != 0.0 && len2 > 0.0) {
    const double rate = (V.c[0][a] - V.c[0][b]) * dx + (V.c[1][a] - V.c[1][b]) * dy +
                        (V.c[2][a] - V.c[2][b]) * dz;
    acc.dissipation += kd * rate * rate / len2;
  }
  if (l0 > 0.0) {
    const double strain = std::abs(stretch) / l0;
    if (std::isnan(strain)) {
      acc.nan_strains += 1.0;
    } else if (strain > acc.strain) {
      acc.strain = strain;
    }
  }
}

// Model spring s, parameters read from the Model.
inline void model_spring(const Springs& sp, const Cols& X, const Cols& V, int s, SpringAcc& acc) {
  const auto k = static_cast<std::size_t>(s);
  spring_scalar(X, V, sp.a[k], sp.b[k], sp.rest_length[k], 0.5 * sp.ks[k], sp.kd[k],
                static_cast<int>(sp.type[k]), acc);
}

// Everything a kernel needs, as raw pointers.
struct Sweep {
  const Ledger::Run* runs;
  const double* rest[2];  // the Ledger's rest lengths, the plan's (Run::rest_source)
  const int* scalar;
  const Springs* springs;
  Cols X, V;
};

// Scalar kernel: the chunk's vector runs spring by spring, then its scalar springs.
void spring_chunk_scalar(const Sweep& w, const Ledger::Chunk& ch, SpringAcc& acc) {
  for (int r = ch.run_begin; r < ch.run_end; ++r) {
    const Ledger::Run& run = w.runs[r];
    const double* rest = w.rest[run.rest_source] + run.rest_first;
    for (int k = 0; k < run.length; ++k) {
      spring_scalar(w.X, w.V, run.a + k, run.a + run.d + k, rest[k * run.rest_stride], run.half_ks,
                    run.kd, run.type, acc);
    }
  }
  for (int q = ch.scalar_begin; q < ch.scalar_end; ++q) model_spring(*w.springs, w.X, w.V, w.scalar[q], acc);
}

// Vertex chunk [begin, end), optionally copying x and v (scalar kernel).
void vertex_chunk_scalar(const Cols& X, const Cols& V, const double* mass, const Vec3& g, int begin,
                         int end, double* const* xc, double* const* vc, VertexAcc& acc) {
  for (int i = begin; i < end; ++i) {
    const double x0 = X.c[0][i], x1 = X.c[1][i], x2 = X.c[2][i];
    const double v0 = V.c[0][i], v1 = V.c[1][i], v2 = V.c[2][i];
    acc.gravity -= mass[i] * (g[0] * x0 + g[1] * x1 + g[2] * x2);
    acc.kinetic2 += mass[i] * (v0 * v0 + v1 * v1 + v2 * v2);
  }
  if (xc != nullptr) {
    for (int d = 0; d < 3; ++d) {
      std::memcpy(xc[d] + begin, X.c[d] + begin, sizeof(double) * static_cast<std::size_t>(end - begin));
      std::memcpy(vc[d] + begin, V.c[d] + begin, sizeof(double) * static_cast<std::size_t>(end - begin));
    }
  }
}

#ifdef ANIMKIT_LEDGER_X86

// No contraction of a * b + c into fma: the lanes keep the scalar kernel's roundings.
#define ANIMKIT_LEDGER_TARGET __attribute__((target("avx2,fma,avx512f"), optimize("fp-contract=off")))

// Sum of the 8 lanes in lane order.
ANIMKIT_LEDGER_TARGET inline double lane_sum(__m512d a) {
  alignas(64) double t[8];
  _mm512_store_pd(t, a);
  double s = t[0];
  for (int j = 1; j < 8; ++j) s += t[j];
  return s;
}

// One block of 8 springs k..k+7 of a vector run (lanes m; the rest of the run for a tail) into
// the lane accumulators: e (energy of the run's type), diss, and the strain as the fraction
// num / den of the largest |stretch| / l0 so far. The System methods' arithmetic per spring
// (square root and division of the processor); lanes with |d|^2 = 0 or NaN go to acc through
// the scalar kernel, which takes care of them as the System methods do.
template <bool kUniformRest, bool kDamped>
ANIMKIT_LEDGER_TARGET inline void block_avx512(const Sweep& w, const Ledger::Run& run,
                                               const double* rest, int k, __mmask8 m,
                                               __m512d& e, __m512d& diss, __m512d& num,
                                               __m512d& den, SpringAcc& acc) {
  const int a = run.a + k, b = run.a + run.d + k;
  __m512d d[3];
  for (int c = 0; c < 3; ++c) {
    d[c] = _mm512_sub_pd(_mm512_maskz_loadu_pd(m, w.X.c[c] + a), _mm512_maskz_loadu_pd(m, w.X.c[c] + b));
  }
  const __m512d len2 = _mm512_add_pd(
      _mm512_add_pd(_mm512_mul_pd(d[0], d[0]), _mm512_mul_pd(d[1], d[1])), _mm512_mul_pd(d[2], d[2]));
  const __mmask8 ok = _mm512_mask_cmp_pd_mask(m, len2, _mm512_setzero_pd(), _CMP_GT_OQ);
  if (ok != m) {
    const unsigned out = static_cast<unsigned>(m) & ~static_cast<unsigned>(ok);
    for (int j = 0; j < 8; ++j) {
      if (out & (1u << j)) {
        spring_scalar(w.X, w.V, a + j, b + j, kUniformRest ? rest[0] : rest[k + j], run.half_ks,
                      run.kd, run.type, acc);
      }
    }
  }
  const __m512d len = _mm512_maskz_sqrt_pd(ok, len2);
  const __m512d l0 = kUniformRest ? _mm512_set1_pd(rest[0]) : _mm512_maskz_loadu_pd(m, rest + k);
  const __m512d stretch = _mm512_sub_pd(len, l0);
  e = _mm512_mask_add_pd(
      e, ok, e, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(run.half_ks), stretch), stretch));
  if (kDamped) {
    __m512d dv[3];
    for (int c = 0; c < 3; ++c) {
      dv[c] = _mm512_sub_pd(_mm512_maskz_loadu_pd(m, w.V.c[c] + a), _mm512_maskz_loadu_pd(m, w.V.c[c] + b));
    }
    const __m512d rate = _mm512_add_pd(
        _mm512_add_pd(_mm512_mul_pd(dv[0], d[0]), _mm512_mul_pd(dv[1], d[1])), _mm512_mul_pd(dv[2], d[2]));
    const __m512d term =
        _mm512_mask_div_pd(_mm512_setzero_pd(), ok,
                           _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(run.kd), rate), rate), len2);
    diss = _mm512_mask_add_pd(diss, ok, diss, term);
  }
  // |stretch| / l0 > num / den  <=>  |stretch| den > num l0 (all non-negative, l0 > 0)
  const __m512d abs_stretch = _mm512_abs_pd(stretch);
  const __mmask8 larger = _mm512_mask_cmp_pd_mask(ok, _mm512_mul_pd(abs_stretch, den),
                                                  _mm512_mul_pd(num, l0), _CMP_GT_OQ);
  num = _mm512_mask_mov_pd(num, larger, abs_stretch);
  den = _mm512_mask_mov_pd(den, larger, l0);
}

// One vector run: full blocks of 8, then the tail under a mask.
template <bool kUniformRest, bool kDamped>
ANIMKIT_LEDGER_TARGET inline void run_avx512(const Sweep& w, const Ledger::Run& run, __m512d& e,
                                             __m512d& diss, __m512d& num, __m512d& den,
                                             SpringAcc& acc) {
  const double* rest = w.rest[run.rest_source] + run.rest_first;
  int k = 0;
  for (; k + 8 <= run.length; k += 8) {
    block_avx512<kUniformRest, kDamped>(w, run, rest, k, static_cast<__mmask8>(0xFF), e, diss, num,
                                        den, acc);
  }
  if (k < run.length) {
    const auto m = static_cast<__mmask8>((1u << (run.length - k)) - 1u);
    block_avx512<kUniformRest, kDamped>(w, run, rest, k, m, e, diss, num, den, acc);
  }
}

ANIMKIT_LEDGER_TARGET void spring_chunk_avx512(const Sweep& w, const Ledger::Chunk& ch,
                                               SpringAcc& acc) {
  __m512d e[kSpringTypeCount] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  __m512d diss = _mm512_setzero_pd();
  __m512d num = _mm512_setzero_pd(), den = _mm512_set1_pd(1.0);
  for (int r = ch.run_begin; r < ch.run_end; ++r) {
    const Ledger::Run& run = w.runs[r];
    __m512d er = _mm512_setzero_pd();
    const bool damped = run.kd != 0.0;
    if (run.rest_stride == 0) {
      if (damped) {
        run_avx512<true, true>(w, run, er, diss, num, den, acc);
      } else {
        run_avx512<true, false>(w, run, er, diss, num, den, acc);
      }
    } else if (damped) {
      run_avx512<false, true>(w, run, er, diss, num, den, acc);
    } else {
      run_avx512<false, false>(w, run, er, diss, num, den, acc);
    }
    e[run.type] = _mm512_add_pd(e[run.type], er);
  }
  for (int t = 0; t < kSpringTypeCount; ++t) acc.energy[t] = lane_sum(e[t]) + acc.energy[t];
  acc.dissipation = lane_sum(diss) + acc.dissipation;
  alignas(64) double n[8], dd[8];
  _mm512_store_pd(n, num);
  _mm512_store_pd(dd, den);
  for (int j = 0; j < 8; ++j) acc.strain = std::max(acc.strain, n[j] / dd[j]);
  for (int q = ch.scalar_begin; q < ch.scalar_end; ++q) model_spring(*w.springs, w.X, w.V, w.scalar[q], acc);
}

ANIMKIT_LEDGER_TARGET void vertex_chunk_avx512(const Cols& X, const Cols& V, const double* mass,
                                               const Vec3& g, int begin, int end,
                                               double* const* xc, double* const* vc,
                                               VertexAcc& acc) {
  const __m512d g0 = _mm512_set1_pd(g[0]), g1 = _mm512_set1_pd(g[1]), g2 = _mm512_set1_pd(g[2]);
  __m512d grav = _mm512_setzero_pd(), kin = _mm512_setzero_pd();
  for (int i = begin; i < end; i += 8) {
    const int left = end - i;
    const __mmask8 m = left >= 8 ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << left) - 1u);
    const __m512d mi = _mm512_maskz_loadu_pd(m, mass + i);
    __m512d x[3], v[3];
    for (int c = 0; c < 3; ++c) {
      x[c] = _mm512_maskz_loadu_pd(m, X.c[c] + i);
      v[c] = _mm512_maskz_loadu_pd(m, V.c[c] + i);
      if (xc != nullptr) {
        _mm512_mask_storeu_pd(xc[c] + i, m, x[c]);
        _mm512_mask_storeu_pd(vc[c] + i, m, v[c]);
      }
    }
    const __m512d gx = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(g0, x[0]), _mm512_mul_pd(g1, x[1])),
                                     _mm512_mul_pd(g2, x[2]));
    grav = _mm512_sub_pd(grav, _mm512_mul_pd(mi, gx));
    const __m512d vv = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(v[0], v[0]), _mm512_mul_pd(v[1], v[1])),
                                     _mm512_mul_pd(v[2], v[2]));
    kin = _mm512_add_pd(kin, _mm512_mul_pd(mi, vv));
  }
  acc.gravity = lane_sum(grav);
  acc.kinetic2 = lane_sum(kin);
}

bool have_avx512() {
  static const bool yes = cpu_allows(CpuFeature::Avx512f) && cpu_allows(CpuFeature::Fma);
  return yes;
}

#endif

// detail::ledger_use_scalar_kernel's setting.
bool force_scalar = false;

// Whether the Model springs perm[first, first + length) of a plan run share ks, kd and type and
// all have l0 > 0 (the vector kernel's runs), and whether their rest lengths are equal too.
void classify(const Springs& sp, const int* idx, int length, bool& vector, bool& uniform_rest) {
  const auto s0 = static_cast<std::size_t>(idx[0]);
  vector = true;
  uniform_rest = true;
  for (int k = 0; k < length; ++k) {
    const auto s = static_cast<std::size_t>(idx[k]);
    if (!(sp.rest_length[s] > 0.0) || sp.ks[s] != sp.ks[s0] || sp.kd[s] != sp.kd[s0] ||
        sp.type[s] != sp.type[s0]) {
      vector = false;
    }
    if (sp.rest_length[s] != sp.rest_length[s0]) uniform_rest = false;
  }
}

}  // namespace

Ledger::Ledger(const System& system) : system_(&system) {
  const Model& model = system.model();
  const Springs& sp = model.springs;
  springs_ = sp.size();
  const kernels::SpringPlan& plan = kernels::SystemAccess::plan(system);
  plan_rest_ = plan.run_params.rest.data();

  // Runs of every class in plan order, then the loose springs.
  const std::size_t ns = sp.size();
  const int chunk = static_cast<int>(std::max<std::size_t>(
      kChunkSprings, (ns + kMaxChunks - 1) / static_cast<std::size_t>(kMaxChunks)));
  Chunk current;
  int in_chunk = 0;
  auto close = [&](bool force) {
    if (in_chunk >= chunk || (force && in_chunk > 0)) {
      current.run_end = static_cast<int>(runs_.size());
      current.scalar_end = static_cast<int>(scalar_.size());
      chunks_.push_back(current);
      current.run_begin = current.run_end;
      current.scalar_begin = current.scalar_end;
      in_chunk = 0;
    }
  };
  for (const kernels::SpringRun& pr : plan.runs) {
    const int* idx = plan.perm.data() + pr.first;
    bool vector = false, uniform_rest = false;
    classify(sp, idx, pr.length, vector, uniform_rest);
    if (vector) {
      Run r;
      r.a = pr.a;
      r.d = pr.d;
      r.length = pr.length;
      r.rest_stride = uniform_rest ? 0 : 1;
      // The plan's copy of the rest lengths in run order when it has them (the force kernel reads
      // the same array: no second copy in the caches), else the Ledger's own.
      bool in_plan = !uniform_rest && plan.run_params.rest.size() == plan.perm.size();
      for (int k = 0; in_plan && k < pr.length; ++k) {
        in_plan = plan.run_params.rest[static_cast<std::size_t>(pr.first + k)] ==
                  sp.rest_length[static_cast<std::size_t>(idx[k])];
      }
      r.rest_source = in_plan ? 1 : 0;
      r.rest_first = in_plan ? pr.first : static_cast<int>(rest_.size());
      const auto s0 = static_cast<std::size_t>(idx[0]);
      r.type = static_cast<int>(sp.type[s0]);
      r.half_ks = 0.5 * sp.ks[s0];
      r.kd = sp.kd[s0];
      for (int k = 0; !in_plan && k < (uniform_rest ? 1 : pr.length); ++k) {
        rest_.push_back(sp.rest_length[static_cast<std::size_t>(idx[k])]);
      }
      runs_.push_back(r);
    } else {
      scalar_.insert(scalar_.end(), idx, idx + pr.length);
    }
    in_chunk += pr.length;
    close(false);
  }
  for (const int s : plan.loose) {
    scalar_.push_back(s);
    ++in_chunk;
    close(false);
  }
  close(true);
  require(static_cast<int>(chunks_.size()) <= kMaxChunks + 1, "Ledger: ", chunks_.size(),
          " spring chunks exceed the limit");

  const int nv = model.num_vertices();
  const int vchunk = std::max(kChunkVertices, (nv + kMaxChunks - 1) / kMaxChunks);
  for (int i = 0; i < nv; i += vchunk) vertex_begin_.push_back(i);
  vertex_begin_.push_back(nv);
}

LedgerTerms Ledger::terms(PointsCRef x, PointsCRef v, Points* x_copy, Points* v_copy) const {
  const System& system = *system_;
  const Model& model = system.model();
  const int nv = model.num_vertices();
  require(model.springs.size() == springs_, "Ledger: the model has ", model.springs.size(),
          " springs, the Ledger was built for ", springs_);
  require(x.rows() == nv && v.rows() == nv && x.cols() == 3 && v.cols() == 3, "Ledger: x and v must be ",
          nv, " by 3 (x is ", x.rows(), " by ", x.cols(), ", v is ", v.rows(), " by ", v.cols(), ")");
  const bool copy = x_copy != nullptr && v_copy != nullptr;
  require(!copy || (x_copy->rows() == nv && v_copy->rows() == nv), "Ledger: x_copy and v_copy must be ",
          nv, " by 3");
  double* xc[3] = {nullptr, nullptr, nullptr};
  double* vc[3] = {nullptr, nullptr, nullptr};
  if (copy) {
    for (int d = 0; d < 3; ++d) {
      xc[d] = x_copy->col(d).data();
      vc[d] = v_copy->col(d).data();
    }
  }
  const Sweep w{runs_.data(), {rest_.data(), plan_rest_}, scalar_.data(), &model.springs, Cols(x), Cols(v)};
  const double* mass = model.mass.data();
  const Vec3 g = system.field().gravity;

  const int nsc = static_cast<int>(chunks_.size());
  const int nvc = static_cast<int>(vertex_begin_.size()) - 1;
  std::array<SpringAcc, kMaxChunks + 1> sacc;
  std::array<VertexAcc, kMaxChunks + 1> vacc;
  bool vector = false;
#ifdef ANIMKIT_LEDGER_X86
  vector = have_avx512() && !force_scalar;
#endif
#pragma omp parallel if (nsc + nvc > 2)
  {
#pragma omp for schedule(static) nowait
    for (int c = 0; c < nvc; ++c) {
      const int begin = vertex_begin_[static_cast<std::size_t>(c)];
      const int end = vertex_begin_[static_cast<std::size_t>(c) + 1];
      VertexAcc& acc = vacc[static_cast<std::size_t>(c)];
      acc = VertexAcc{};
#ifdef ANIMKIT_LEDGER_X86
      if (vector) {
        vertex_chunk_avx512(w.X, w.V, mass, g, begin, end, copy ? xc : nullptr, vc, acc);
        continue;
      }
#endif
      vertex_chunk_scalar(w.X, w.V, mass, g, begin, end, copy ? xc : nullptr, vc, acc);
    }
#pragma omp for schedule(static)
    for (int c = 0; c < nsc; ++c) {
      SpringAcc& acc = sacc[static_cast<std::size_t>(c)];
      acc = SpringAcc{};
#ifdef ANIMKIT_LEDGER_X86
      if (vector) {
        spring_chunk_avx512(w, chunks_[static_cast<std::size_t>(c)], acc);
        continue;
      }
#endif
      spring_chunk_scalar(w, chunks_[static_cast<std::size_t>(c)], acc);
    }
  }
  (void)vector;

  SpringAcc s;
  for (int c = 0; c < nsc; ++c) {
    const SpringAcc& p = sacc[static_cast<std::size_t>(c)];
    for (int t = 0; t < kSpringTypeCount; ++t) s.energy[t] += p.energy[t];
    s.dissipation += p.dissipation;
    s.strain = std::max(s.strain, p.strain);
    s.nan_strains += p.nan_strains;
  }
  VertexAcc u;
  for (int c = 0; c < nvc; ++c) {
    const VertexAcc& p = vacc[static_cast<std::size_t>(c)];
    u.gravity += p.gravity;
    u.kinetic2 += p.kinetic2;
  }

  LedgerTerms out;
  for (int t = 0; t < kSpringTypeCount; ++t) out.spring[static_cast<std::size_t>(t)] = s.energy[t];
  out.max_strain = s.nan_strains > 0.0 ? std::numeric_limits<double>::quiet_NaN() : s.strain;
  out.gravity = u.gravity;
  out.kinetic = 0.5 * u.kinetic2;
  const double c_air = system.field().air_damping;
  out.dissipation_rate = s.dissipation + (c_air != 0.0 ? u.kinetic2 * c_air : 0.0);
  out.finite = (std::isfinite(u.gravity) && std::isfinite(u.kinetic2)) ||
               (x.allFinite() && v.allFinite());
  return out;
}

LedgerTerms ledger_terms(const System& system, PointsCRef x, PointsCRef v) {
  return Ledger(system).terms(x, v);
}

bool detail::ledger_use_scalar_kernel(bool scalar) {
  const bool previous = force_scalar;
  force_scalar = scalar;
  return previous;
}

}  // namespace animkit::cloth
