// Per-spring and per-triangle strain and elastic energy density (see cloth/diagnostics.h).
#include "cloth/diagnostics.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>

#include "common/cpu_features.h"
#include "common/error.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ANIMKIT_DIAGNOSTICS_AVX512 1
#else
#define ANIMKIT_DIAGNOSTICS_AVX512 0
#endif

namespace animkit::cloth {

namespace {

// Loops over fewer items than this run on the calling thread.
constexpr Eigen::Index kParallelMin = 4096;
// Springs per work item of the spring pass (static schedule: a fixed split, any thread count).
constexpr Eigen::Index kSpringChunk = 1024;
// Set by detail::diagnostics_use_scalar_kernels (tests).
std::atomic<bool> force_scalar{false};

// Items per block of the vertex and triangle passes (one AVX-512 register of doubles).
constexpr int kLanes = 8;
// Blocks per work item of the vertex and triangle passes.
constexpr Eigen::Index kBlockChunk = 64;

// Kinds of a block of 8 springs in run order: a and b each increase by one (kContiguous); the
// rest lengths and the stiffnesses are bitwise equal over the block (kUniform).
// kEdge: some spring of the block lies along a triangle's edge (else its strain is never read
// and the vector kernel skips it).
constexpr unsigned char kContiguous = 1, kUniform = 2, kEdge = 4;

// Inputs and outputs of the spring pass: positions by column (x(i, k) = x[k][i]), the springs'
// ends, rest lengths and stiffnesses; out per spring the strain and half the elastic energy.
struct SpringPass {
  const double* x[3];
  const unsigned char* contiguous;  ///< per block of 8 springs: kContiguous | kUniform
  const int* a;
  const int* b;
  const double* rest;
  const double* ks;
  // Per block j of 8 springs: the first spring's ends (read when kContiguous) and its rest length
  // and stiffness (read when kUniform).
  const int* block_a;
  const int* block_b;
  const double* block_rest;
  const double* block_ks;
  double* strain;
  double* half_energy;
};

// Springs [s0, s1): l = |x_a - x_b| = sqrt(dx^2 + (dy^2 + dz^2)) (the association of Eigen's
// norm() of a 3-vector, which the previous per-triangle formulas used), e = l - l0,
// strain = e / l0 (0 unless l0 > 0: such a spring never wins a triangle's strain), half energy
// = 1/4 ks e^2 (as (0.25 ks) e e).
void spring_pass_scalar(const SpringPass& p, Eigen::Index s0, Eigen::Index s1) {
  for (Eigen::Index s = s0; s < s1; ++s) {
    const int a = p.a[s], b = p.b[s];
    const double dx = p.x[0][a] - p.x[0][b], dy = p.x[1][a] - p.x[1][b], dz = p.x[2][a] - p.x[2][b];
    const double e = std::sqrt(dx * dx + (dy * dy + dz * dz)) - p.rest[s];
    p.strain[s] = p.rest[s] > 0.0 ? e / p.rest[s] : 0.0;
    p.half_energy[s] = 0.25 * p.ks[s] * e * e;
  }
}

#if ANIMKIT_DIAGNOSTICS_AVX512
// x[index[l]] for the 8 lanes (the masked form: the plain one reads an undefined source register).
__attribute__((target("avx512f"))) inline __m512d gather(__m256i index, const double* x) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), static_cast<__mmask8>(0xff), index, x, 8);
}

// The spring pass 8 springs per register (s0 a multiple of 8; run blocks by plain loads of x and
// their broadcast parameters, the others by gathers): the scalar kernel's IEEE operations in its order (explicit multiplies
// and adds compiled without contraction into FMA), so the results are the same bitwise.
__attribute__((target("avx512f"), optimize("fp-contract=off"))) void spring_pass_avx512(
    const SpringPass& p, Eigen::Index s0, Eigen::Index s1) {
  const __m512d zero = _mm512_setzero_pd(), quarter = _mm512_set1_pd(0.25);
  Eigen::Index s = s0;
  for (; s + 8 <= s1; s += 8) {
    __m512d dx, dy, dz, rest, ks;
    const Eigen::Index j = s / 8;
    const unsigned char kind = p.contiguous[j];
    if (kind & kContiguous) {
      const int a = p.block_a[j], b = p.block_b[j];
      dx = _mm512_sub_pd(_mm512_loadu_pd(p.x[0] + a), _mm512_loadu_pd(p.x[0] + b));
      dy = _mm512_sub_pd(_mm512_loadu_pd(p.x[1] + a), _mm512_loadu_pd(p.x[1] + b));
      dz = _mm512_sub_pd(_mm512_loadu_pd(p.x[2] + a), _mm512_loadu_pd(p.x[2] + b));
    } else {
      const __m256i ia = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p.a + s));
      const __m256i ib = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p.b + s));
      dx = _mm512_sub_pd(gather(ia, p.x[0]), gather(ib, p.x[0]));
      dy = _mm512_sub_pd(gather(ia, p.x[1]), gather(ib, p.x[1]));
      dz = _mm512_sub_pd(gather(ia, p.x[2]), gather(ib, p.x[2]));
    }
    if (kind & kUniform) {
      rest = _mm512_set1_pd(p.block_rest[j]);
      ks = _mm512_set1_pd(p.block_ks[j]);
    } else {
      rest = _mm512_loadu_pd(p.rest + s);
      ks = _mm512_loadu_pd(p.ks + s);
    }
    const __m512d l2 =
        _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_add_pd(_mm512_mul_pd(dy, dy), _mm512_mul_pd(dz, dz)));
    const __m512d e =
        _mm512_sub_pd(_mm512_mask_sqrt_pd(zero, static_cast<__mmask8>(0xff), l2), rest);
    if (kind & kEdge) {
      const __mmask8 positive = _mm512_cmp_pd_mask(rest, zero, _CMP_GT_OQ);
      _mm512_storeu_pd(p.strain + s, _mm512_maskz_div_pd(positive, e, rest));
    }
    _mm512_storeu_pd(p.half_energy + s, _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(quarter, ks), e), e));
  }
  spring_pass_scalar(p, s, s1);
}
#endif

// Lists (CSR: item r's entries ids[offsets[r] .. offsets[r + 1])) regrouped in blocks of kLanes
// items, each padded to its longest list with -1: block j's slot k, lane l at
// slots[start[j] + kLanes k + l].
void to_blocks(const std::vector<int>& offsets, const std::vector<int>& ids, std::vector<int>& start,
               std::vector<int>& slots) {
  const std::size_t items = offsets.size() - 1, blocks = (items + kLanes - 1) / kLanes;
  start.assign(blocks + 1, 0);
  slots.clear();
  for (std::size_t j = 0; j < blocks; ++j) {
    const std::size_t r0 = j * kLanes, r1 = std::min(items, r0 + kLanes);
    int width = 0;
    for (std::size_t r = r0; r < r1; ++r) width = std::max(width, offsets[r + 1] - offsets[r]);
    slots.resize(slots.size() + static_cast<std::size_t>(width) * kLanes, -1);
    for (std::size_t r = r0; r < r1; ++r)
      for (int k = 0; k < offsets[r + 1] - offsets[r]; ++k)
        slots[static_cast<std::size_t>(start[j]) + static_cast<std::size_t>(k) * kLanes + (r - r0)] =
            ids[static_cast<std::size_t>(offsets[r] + k)];
    start[j + 1] = static_cast<int>(slots.size());
  }
}

// Inputs and outputs of the vertex and triangle passes (blocks of kLanes; see to_blocks).
struct GatherPass {
  Eigen::Index nv, nf, nf_padded;
  const int* vertex_start;
  const int* vertex_slots;
  const double* vertex_area;
  const double* half_energy;
  double* vertex_density;
  const int* triangle_start;
  const int* triangle_slots;
  const int* corners;
  const double* spring_strain;
  double* strain;
  double* density;
};

// Vertices of blocks [j0, j1): E_i = the halves of vertex i's springs summed in spring order from
// 0, then E_i / A_i (0 unless A_i > 0: such vertices add nothing to a triangle).
void vertex_pass_scalar(const GatherPass& p, Eigen::Index j0, Eigen::Index j1) {
  for (Eigen::Index j = j0; j < j1; ++j) {
    const int width = (p.vertex_start[j + 1] - p.vertex_start[j]) / kLanes;
    for (Eigen::Index i = j * kLanes; i < std::min(p.nv, (j + 1) * kLanes); ++i) {
      const int* slot = p.vertex_slots + p.vertex_start[j] + (i - j * kLanes);
      double e = 0.0;
      for (int k = 0; k < width && slot[k * kLanes] >= 0; ++k) e += p.half_energy[slot[k * kLanes]];
      p.vertex_density[i] = p.vertex_area[i] > 0.0 ? e / p.vertex_area[i] : 0.0;
    }
  }
}

// Triangles of blocks [j0, j1): density = (0 + q_0) + q_1 + q_2 over the corners' E_i / A_i
// (adding the 0 of a vertex without area is exact), strain = the signed strain of largest
// magnitude among the springs along the edges, in edge order (0 if none; a spring with
// l0 <= 0 has strain 0 and so never wins).
void triangle_pass_scalar(const GatherPass& p, Eigen::Index j0, Eigen::Index j1) {
  for (Eigen::Index j = j0; j < j1; ++j) {
    const int width = (p.triangle_start[j + 1] - p.triangle_start[j]) / kLanes;
    for (Eigen::Index t = j * kLanes; t < std::min(p.nf, (j + 1) * kLanes); ++t) {
      double d = 0.0;
      for (int c = 0; c < 3; ++c) d += p.vertex_density[p.corners[c * p.nf_padded + t]];
      p.density[t] = d;
      const int* slot = p.triangle_slots + p.triangle_start[j] + (t - j * kLanes);
      double worst = 0.0;
      for (int k = 0; k < width && slot[k * kLanes] >= 0; ++k) {
        const double value = p.spring_strain[slot[k * kLanes]];
        if (std::abs(value) > std::abs(worst)) worst = value;
      }
      p.strain[t] = worst;
    }
  }
}

#if ANIMKIT_DIAGNOSTICS_AVX512
// The lanes of the low 8 int32 of `index` that are >= 0.
__attribute__((target("avx512f"))) inline __mmask8 valid_lanes(__m256i index) {
  return static_cast<__mmask8>(_mm512_mask_cmpge_epi32_mask(static_cast<__mmask16>(0xff),
                                                            _mm512_castsi256_si512(index),
                                                            _mm512_setzero_si512()));
}

// The vertex pass, one block of 8 vertices per register: the scalar kernel's additions lane by
// lane in the same order (masked past each list's end), so the same bitwise.
__attribute__((target("avx512f"), optimize("fp-contract=off"))) void vertex_pass_avx512(
    const GatherPass& p, Eigen::Index j0, Eigen::Index j1) {
  const __m512d zero = _mm512_setzero_pd();
  for (Eigen::Index j = j0; j < j1; ++j) {
    const int width = (p.vertex_start[j + 1] - p.vertex_start[j]) / kLanes;
    const int* slots = p.vertex_slots + p.vertex_start[j];
    __m512d e = zero;
    for (int k = 0; k < width; ++k) {
      const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slots + k * kLanes));
      const __mmask8 m = valid_lanes(index);
      e = _mm512_mask_add_pd(e, m, e, _mm512_mask_i32gather_pd(zero, m, index, p.half_energy, 8));
    }
    const Eigen::Index i0 = j * kLanes;
    const __mmask8 lanes = static_cast<__mmask8>(p.nv - i0 >= kLanes ? 0xff : (1u << (p.nv - i0)) - 1);
    const __m512d area = _mm512_maskz_loadu_pd(lanes, p.vertex_area + i0);
    const __mmask8 positive = _mm512_mask_cmp_pd_mask(lanes, area, zero, _CMP_GT_OQ);
    _mm512_mask_storeu_pd(p.vertex_density + i0, lanes, _mm512_maskz_div_pd(positive, e, area));
  }
}

// The triangle pass, one block of 8 triangles per register, as the scalar kernel lane by lane.
__attribute__((target("avx512f"), optimize("fp-contract=off"))) void triangle_pass_avx512(
    const GatherPass& p, Eigen::Index j0, Eigen::Index j1) {
  const __m512d zero = _mm512_setzero_pd();
  const __mmask8 all = static_cast<__mmask8>(0xff);
  for (Eigen::Index j = j0; j < j1; ++j) {
    const Eigen::Index t0 = j * kLanes;
    __m512d d = zero;
    for (int c = 0; c < 3; ++c) {
      const __m256i corner =
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p.corners + c * p.nf_padded + t0));
      d = _mm512_add_pd(d, _mm512_mask_i32gather_pd(zero, all, corner, p.vertex_density, 8));
    }
    const int width = (p.triangle_start[j + 1] - p.triangle_start[j]) / kLanes;
    const int* slots = p.triangle_slots + p.triangle_start[j];
    __m512d worst = zero;
    for (int k = 0; k < width; ++k) {
      const __m256i index = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slots + k * kLanes));
      const __mmask8 m = valid_lanes(index);
      const __m512d value = _mm512_mask_i32gather_pd(zero, m, index, p.spring_strain, 8);
      const __mmask8 larger =
          _mm512_mask_cmp_pd_mask(m, _mm512_abs_pd(value), _mm512_abs_pd(worst), _CMP_GT_OQ);
      worst = _mm512_mask_mov_pd(worst, larger, value);
    }
    const __mmask8 lanes = static_cast<__mmask8>(p.nf - t0 >= kLanes ? 0xff : (1u << (p.nf - t0)) - 1);
    _mm512_mask_storeu_pd(p.density + t0, lanes, d);
    _mm512_mask_storeu_pd(p.strain + t0, lanes, worst);
  }
}
#endif

using GatherKernel = void (*)(const GatherPass&, Eigen::Index, Eigen::Index);
GatherKernel vertex_kernel() {
#if ANIMKIT_DIAGNOSTICS_AVX512
  static const bool avx512 = cpu_allows(CpuFeature::Avx512f);
  if (avx512 && !force_scalar.load(std::memory_order_relaxed)) return vertex_pass_avx512;
#endif
  return vertex_pass_scalar;
}
GatherKernel triangle_kernel() {
#if ANIMKIT_DIAGNOSTICS_AVX512
  static const bool avx512 = cpu_allows(CpuFeature::Avx512f);
  if (avx512 && !force_scalar.load(std::memory_order_relaxed)) return triangle_pass_avx512;
#endif
  return triangle_pass_scalar;
}

using SpringKernel = void (*)(const SpringPass&, Eigen::Index, Eigen::Index);
SpringKernel spring_kernel() {
#if ANIMKIT_DIAGNOSTICS_AVX512
  static const bool avx512 = cpu_allows(CpuFeature::Avx512f);
  if (avx512 && !force_scalar.load(std::memory_order_relaxed)) return spring_pass_avx512;
#endif
  return spring_pass_scalar;
}

}  // namespace

bool detail::diagnostics_use_scalar_kernels(bool scalar) { return force_scalar.exchange(scalar); }

ElementDiagnostics::ElementDiagnostics(const Model& model) {
  model.validate();
  const std::size_t ns = model.springs.size();
  a_ = model.springs.a;
  b_ = model.springs.b;
  rest_ = model.springs.rest_length;
  ks_ = model.springs.ks;
  triangles_ = model.triangles;
  const int nv = model.num_vertices();
  const Eigen::Index nf = triangles_.rows();

  area0_.resize(nf);
  vertex_area_ = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Vec3 p0 = model.x0.row(triangles_(t, 0)), p1 = model.x0.row(triangles_(t, 1)),
               p2 = model.x0.row(triangles_(t, 2));
    area0_[t] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int c = 0; c < 3; ++c) vertex_area_[triangles_(t, c)] += area0_[t];
  }

  // The springs' order for triangles(): by (b - a, a), so that a grid's rows become runs.
  std::vector<int> order(ns);
  for (std::size_t s = 0; s < ns; ++s) order[s] = static_cast<int>(s);
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) {
    const auto up = static_cast<std::size_t>(p), uq = static_cast<std::size_t>(q);
    const long dp = static_cast<long>(b_[up]) - a_[up], dq = static_cast<long>(b_[uq]) - a_[uq];
    return dp != dq ? dp < dq : a_[up] < a_[uq];
  });
  std::vector<int> position(ns);
  run_a_.resize(ns);
  run_b_.resize(ns);
  run_rest_.resize(ns);
  run_ks_.resize(ns);
  for (std::size_t r = 0; r < ns; ++r) {
    const auto s = static_cast<std::size_t>(order[r]);
    position[s] = static_cast<int>(r);
    run_a_[r] = a_[s];
    run_b_[r] = b_[s];
    run_rest_[r] = rest_[s];
    run_ks_[r] = ks_[s];
  }
  run_contiguous_.assign(ns / 8, 0);
  block_a_.assign(ns / 8, 0);
  block_b_.assign(ns / 8, 0);
  block_rest_.assign(ns / 8, 0.0);
  block_ks_.assign(ns / 8, 0.0);
  for (std::size_t j = 0; j < ns / 8; ++j) {
    const std::size_t r = 8 * j;
    bool run = true, uniform = true;
    for (std::size_t k = 1; k < 8; ++k) {
      run = run && run_a_[r + k] == run_a_[r] + static_cast<int>(k) &&
            run_b_[r + k] == run_b_[r] + static_cast<int>(k);
      uniform = uniform && std::memcmp(&run_rest_[r + k], &run_rest_[r], sizeof(double)) == 0 &&
                std::memcmp(&run_ks_[r + k], &run_ks_[r], sizeof(double)) == 0;
    }
    run_contiguous_[j] = static_cast<unsigned char>((run ? kContiguous : 0) | (uniform ? kUniform : 0));
    block_a_[j] = run_a_[r];
    block_b_[j] = run_b_[r];
    block_rest_[j] = run_rest_[r];
    block_ks_[j] = run_ks_[r];
  }

  // Springs keyed by their undirected vertex pair, to find those along each triangle edge.
  std::vector<std::array<int, 3>> pairs(ns);
  for (std::size_t s = 0; s < ns; ++s)
    pairs[s] = {std::min(a_[s], b_[s]), std::max(a_[s], b_[s]), static_cast<int>(s)};
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> edge_offsets(static_cast<std::size_t>(nf) + 1, 0), edge_springs;
  for (Eigen::Index t = 0; t < nf; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int u = triangles_(t, k), w = triangles_(t, (k + 1) % 3);
      const std::array<int, 3> lo{std::min(u, w), std::max(u, w), -1};
      auto it = std::lower_bound(pairs.begin(), pairs.end(), lo);
      for (; it != pairs.end() && (*it)[0] == lo[0] && (*it)[1] == lo[1]; ++it)
        edge_springs.push_back(position[static_cast<std::size_t>((*it)[2])]);
    }
    edge_offsets[static_cast<std::size_t>(t) + 1] = static_cast<int>(edge_springs.size());
  }
  to_blocks(edge_offsets, edge_springs, triangle_block_start_, triangle_slots_);
  for (const int r : edge_springs)
    if (static_cast<std::size_t>(r) / 8 < run_contiguous_.size())
      run_contiguous_[static_cast<std::size_t>(r) / 8] |= kEdge;

  // Vertex -> incident springs (counting sort by vertex; each list in increasing spring order).
  std::vector<int> vertex_offsets(static_cast<std::size_t>(nv) + 1, 0);
  for (std::size_t s = 0; s < ns; ++s) {
    ++vertex_offsets[static_cast<std::size_t>(a_[s]) + 1];
    ++vertex_offsets[static_cast<std::size_t>(b_[s]) + 1];
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(nv); ++i)
    vertex_offsets[i + 1] += vertex_offsets[i];
  std::vector<int> vertex_springs(2 * ns);
  std::vector<int> fill(vertex_offsets.begin(), vertex_offsets.end() - 1);
  for (std::size_t s = 0; s < ns; ++s) {
    vertex_springs[static_cast<std::size_t>(fill[static_cast<std::size_t>(a_[s])]++)] = position[s];
    vertex_springs[static_cast<std::size_t>(fill[static_cast<std::size_t>(b_[s])]++)] = position[s];
  }
  to_blocks(vertex_offsets, vertex_springs, vertex_block_start_, vertex_slots_);

  const Eigen::Index nf_padded = (nf + kLanes - 1) / kLanes * kLanes;
  corners_.assign(static_cast<std::size_t>(3 * nf_padded), 0);
  for (int c = 0; c < 3; ++c)
    for (Eigen::Index t = 0; t < nf; ++t)
      corners_[static_cast<std::size_t>(c * nf_padded + t)] = triangles_(t, c);
}

void ElementDiagnostics::springs(PointsCRef x, Eigen::VectorXd& strain,
                                 Eigen::VectorXd& density) const {
  const Eigen::Index ns = static_cast<Eigen::Index>(rest_.size());
  require(x.rows() == vertex_area_.size(), "ElementDiagnostics::springs: x has ", x.rows(),
          " rows, expected #V = ", vertex_area_.size());
  strain.resize(ns);
  density.resize(ns);
#pragma omp parallel for schedule(static) if (ns >= kParallelMin)
  for (Eigen::Index s = 0; s < ns; ++s) {
    const std::size_t k = static_cast<std::size_t>(s);
    const double l0 = rest_[k];
    const double l = (x.row(a_[k]) - x.row(b_[k])).norm();
    if (l0 > 0.0) {
      const double e = l - l0;
      strain[s] = e / l0;
      density[s] = 0.5 * ks_[k] * e * e / l0;
    } else {
      strain[s] = 0.0;
      density[s] = 0.0;
    }
  }
}

void ElementDiagnostics::triangles(PointsCRef x, Eigen::VectorXd& strain,
                                   Eigen::VectorXd& density) const {
  Workspace work;
  triangles(x, strain, density, work);
}

void ElementDiagnostics::triangles(PointsCRef x, Eigen::VectorXd& strain, Eigen::VectorXd& density,
                                   Workspace& work) const {
  const Eigen::Index nv = vertex_area_.size();
  require(x.rows() == nv, "ElementDiagnostics::triangles: x has ", x.rows(), " rows, expected #V = ",
          nv);
  const Eigen::Index nf = triangles_.rows();
  const Eigen::Index ns = static_cast<Eigen::Index>(rest_.size());
  strain.resize(nf);
  density.resize(nf);
  work.spring_strain.resize(ns);
  work.spring_half_energy.resize(ns);
  work.vertex_density.resize(nv);
  double* spring_strain = work.spring_strain.data();
  double* half_energy = work.spring_half_energy.data();
  const SpringPass pass{{x.col(0).data(), x.col(1).data(), x.col(2).data()},
                        run_contiguous_.data(),
                        run_a_.data(),
                        run_b_.data(),
                        run_rest_.data(),
                        run_ks_.data(),
                        block_a_.data(),
                        block_b_.data(),
                        block_rest_.data(),
                        block_ks_.data(),
                        spring_strain,
                        half_energy};
  const SpringKernel kernel = spring_kernel();
  const Eigen::Index chunks = (ns + kSpringChunk - 1) / kSpringChunk;
  const Eigen::Index nf_padded = (nf + kLanes - 1) / kLanes * kLanes;
  const GatherPass gather{nv,
                          nf,
                          nf_padded,
                          vertex_block_start_.data(),
                          vertex_slots_.data(),
                          vertex_area_.data(),
                          half_energy,
                          work.vertex_density.data(),
                          triangle_block_start_.data(),
                          triangle_slots_.data(),
                          corners_.data(),
                          spring_strain,
                          strain.data(),
                          density.data()};
  const GatherKernel vertices = vertex_kernel(), faces = triangle_kernel();
  const Eigen::Index vertex_blocks = static_cast<Eigen::Index>(vertex_block_start_.size()) - 1;
  const Eigen::Index triangle_blocks = static_cast<Eigen::Index>(triangle_block_start_.size()) - 1;
  const Eigen::Index vertex_chunks = (vertex_blocks + kBlockChunk - 1) / kBlockChunk;
  const Eigen::Index triangle_chunks = (triangle_blocks + kBlockChunk - 1) / kBlockChunk;

#pragma omp parallel if (ns + nf >= kParallelMin)
  {
    // Each spring once: strain (l - l0) / l0 and half its energy 1/4 ks (l - l0)^2.
#pragma omp for schedule(static)
    for (Eigen::Index c = 0; c < chunks; ++c)
      kernel(pass, c * kSpringChunk, std::min(ns, (c + 1) * kSpringChunk));
    // E_i / A_i per vertex, gathering its springs' halves.
#pragma omp for schedule(static)
    for (Eigen::Index c = 0; c < vertex_chunks; ++c)
      vertices(gather, c * kBlockChunk, std::min(vertex_blocks, (c + 1) * kBlockChunk));
    // Per triangle, gathering its corners and its edge springs.
#pragma omp for schedule(static)
    for (Eigen::Index c = 0; c < triangle_chunks; ++c)
      faces(gather, c * kBlockChunk, std::min(triangle_blocks, (c + 1) * kBlockChunk));
  }
}

}  // namespace animkit::cloth
