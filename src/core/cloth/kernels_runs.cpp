// Spring runs (see cloth/kernels_runs.h).
#include "cloth/kernels_runs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <tuple>

#include "common/cpu_features.h"
#include "common/error.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define ANIMKIT_RUNS_X86 1
#endif

namespace animkit::cloth::kernels {

SpringPlan plan_springs(const Springs& sp, int nv, int parts, int min_run, int max_run, int tile) {
  SpringPlan plan;
  plan.parts = std::max(1, parts);
  const int np = plan.parts;
  tile = std::max(1, tile);
  plan.part_begin.resize(static_cast<std::size_t>(np) + 1);
  for (int p = 0; p <= np; ++p) {
    plan.part_begin[static_cast<std::size_t>(p)] =
        static_cast<int>(static_cast<long long>(nv) * p / np);
  }
  // Tiles of each part: [begin, begin + tile), ..., the last one shorter.
  plan.part_tiles.assign(static_cast<std::size_t>(np) + 1, 0);
  for (int p = 0; p < np; ++p) {
    plan.part_tiles[static_cast<std::size_t>(p)] = static_cast<int>(plan.tile_begin.size());
    const int end = plan.part_begin[static_cast<std::size_t>(p) + 1];
    for (int b = plan.part_begin[static_cast<std::size_t>(p)]; b < end; b += tile) {
      plan.tile_begin.push_back(b);
    }
  }
  const int nt = static_cast<int>(plan.tile_begin.size());
  plan.part_tiles[static_cast<std::size_t>(np)] = nt;
  plan.tile_begin.push_back(nv);
  auto part_of = [&](int i) {
    return static_cast<int>(std::upper_bound(plan.part_begin.begin() + 1, plan.part_begin.end() - 1, i) -
                            (plan.part_begin.begin() + 1));
  };
  auto tile_of = [&](int i) {
    return static_cast<int>(std::upper_bound(plan.tile_begin.begin() + 1, plan.tile_begin.end() - 1, i) -
                            (plan.tile_begin.begin() + 1));
  };
  // Class of a spring with ends a < b (or a == b): the tile of a if both ends share a part, else
  // the crossing class nt.
  auto class_of = [&](int a, int b) { return part_of(a) == part_of(b) ? tile_of(a) : nt; };

  // (d, a, spring) for every spring with distinct ends, sorted.
  const std::size_t ns = sp.size();
  plan.springs = ns;
  std::vector<std::array<int, 3>> e;
  e.reserve(ns);
  std::vector<std::vector<int>> loose(static_cast<std::size_t>(nt) + 1);
  for (std::size_t s = 0; s < ns; ++s) {
    const int a = std::min(sp.a[s], sp.b[s]), b = std::max(sp.a[s], sp.b[s]);
    if (a == b) {
      loose[static_cast<std::size_t>(class_of(a, b))].push_back(static_cast<int>(s));
    } else {
      e.push_back({b - a, a, static_cast<int>(s)});
    }
  }
  std::sort(e.begin(), e.end());

  // Maximal runs of consecutive a within one d, cut where the class changes and at max_run.
  struct Piece {
    SpringRun run;
    int cls;
    std::size_t begin;  // into e
  };
  std::vector<Piece> pieces;
  std::size_t i = 0;
  while (i < e.size()) {
    std::size_t j = i + 1;
    while (j < e.size() && e[j][0] == e[i][0] && e[j][1] == e[j - 1][1] + 1) ++j;
    // [i, j) is a maximal run; split by class and length.
    std::size_t k = i;
    while (k < j) {
      const int cls = class_of(e[k][1], e[k][1] + e[k][0]);
      std::size_t m = k + 1;
      while (m < j && m - k < static_cast<std::size_t>(max_run) &&
             class_of(e[m][1], e[m][1] + e[m][0]) == cls) {
        ++m;
      }
      if (m - k >= static_cast<std::size_t>(min_run)) {
        SpringRun r;
        r.a = e[k][1];
        r.d = e[k][0];
        r.length = static_cast<int>(m - k);
        pieces.push_back({r, cls, k});
      } else {
        for (std::size_t q = k; q < m; ++q) loose[static_cast<std::size_t>(cls)].push_back(e[q][2]);
      }
      k = m;
    }
    i = j;
  }
  std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& x, const Piece& y) {
    return std::tie(x.cls, x.run.a, x.run.d) < std::tie(y.cls, y.run.a, y.run.d);
  });

  // Runs and loose springs by class (tiles in order, then the crossing class).
  plan.tile_runs.assign(static_cast<std::size_t>(nt) + 2, 0);
  plan.runs.reserve(pieces.size());
  plan.perm.reserve(e.size());
  for (const Piece& pc : pieces) {
    SpringRun r = pc.run;
    r.first = static_cast<int>(plan.perm.size());
    for (int q = 0; q < r.length; ++q) plan.perm.push_back(e[pc.begin + static_cast<std::size_t>(q)][2]);
    plan.runs.push_back(r);
    ++plan.tile_runs[static_cast<std::size_t>(pc.cls) + 1];
  }
  for (int c = 0; c <= nt; ++c) plan.tile_runs[static_cast<std::size_t>(c) + 1] += plan.tile_runs[static_cast<std::size_t>(c)];
  plan.run_springs = plan.perm.size();
  plan.tile_loose.assign(static_cast<std::size_t>(nt) + 2, 0);
  for (int c = 0; c <= nt; ++c) {
    auto& l = loose[static_cast<std::size_t>(c)];
    std::sort(l.begin(), l.end());
    plan.loose.insert(plan.loose.end(), l.begin(), l.end());
    plan.tile_loose[static_cast<std::size_t>(c) + 1] = static_cast<int>(plan.loose.size());
  }
  // The classes of the parts: their tiles together.
  plan.run_offsets.resize(static_cast<std::size_t>(np) + 2);
  plan.loose_offsets.resize(static_cast<std::size_t>(np) + 2);
  for (int c = 0; c <= np; ++c) {
    const auto t = static_cast<std::size_t>(plan.part_tiles[static_cast<std::size_t>(c)]);
    plan.run_offsets[static_cast<std::size_t>(c)] = plan.tile_runs[t];
    plan.loose_offsets[static_cast<std::size_t>(c)] = plan.tile_loose[t];
  }
  plan.run_offsets[static_cast<std::size_t>(np) + 1] = static_cast<int>(plan.runs.size());
  plan.loose_offsets[static_cast<std::size_t>(np) + 1] = static_cast<int>(plan.loose.size());
  plan.tile_runs.pop_back();
  plan.tile_loose.pop_back();

  // Reach of each tile (running maximum of the larger ends within its part).
  auto larger_end = [&](int s) {
    return std::max(sp.a[static_cast<std::size_t>(s)], sp.b[static_cast<std::size_t>(s)]);
  };
  plan.tile_reach.assign(static_cast<std::size_t>(nt), 0);
  for (int p = 0; p < np; ++p) {
    int reach = 0;
    for (int t = plan.part_tiles[static_cast<std::size_t>(p)]; t < plan.part_tiles[static_cast<std::size_t>(p) + 1]; ++t) {
      const auto ts = static_cast<std::size_t>(t);
      reach = std::max(reach, plan.tile_begin[ts + 1]);
      for (int r = plan.tile_runs[ts]; r < plan.tile_runs[ts + 1]; ++r) {
        const SpringRun& run = plan.runs[static_cast<std::size_t>(r)];
        reach = std::max(reach, run.a + run.d + run.length);
      }
      for (int q = plan.tile_loose[ts]; q < plan.tile_loose[ts + 1]; ++q) {
        reach = std::max(reach, larger_end(plan.loose[static_cast<std::size_t>(q)]) + 1);
      }
      plan.tile_reach[ts] = reach;
    }
  }
  // Vertices touched by crossing springs, per part.
  plan.defer_begin.assign(static_cast<std::size_t>(np), nv);
  plan.defer_end.assign(static_cast<std::size_t>(np), 0);
  auto defer = [&](int vtx) {
    const auto p = static_cast<std::size_t>(part_of(vtx));
    plan.defer_begin[p] = std::min(plan.defer_begin[p], vtx);
    plan.defer_end[p] = std::max(plan.defer_end[p], vtx + 1);
  };
  for (int r = plan.run_offsets[static_cast<std::size_t>(np)]; r < plan.run_offsets[static_cast<std::size_t>(np) + 1]; ++r) {
    const SpringRun& run = plan.runs[static_cast<std::size_t>(r)];
    for (int k = 0; k < run.length; ++k) {
      defer(run.a + k);
      defer(run.a + run.d + k);
    }
  }
  for (int q = plan.loose_offsets[static_cast<std::size_t>(np)]; q < plan.loose_offsets[static_cast<std::size_t>(np) + 1]; ++q) {
    const auto s = static_cast<std::size_t>(plan.loose[static_cast<std::size_t>(q)]);
    defer(sp.a[s]);
    defer(sp.b[s]);
  }
  for (int p = 0; p < np; ++p) {
    const auto ps = static_cast<std::size_t>(p);
    if (plan.defer_begin[ps] >= plan.defer_end[ps]) {
      plan.defer_begin[ps] = plan.defer_end[ps] = plan.part_begin[ps + 1];
    }
  }
  refresh_parameters(plan, sp);
  return plan;
}

void refresh_parameters(SpringPlan& plan, const Springs& sp) {
  require(sp.size() == plan.springs, "refresh_parameters: the model has ", sp.size(),
          " springs, the plan ", plan.springs, " (a new System is needed when springs are added or removed)");
  auto copy = [&](const std::vector<int>& list, SpringParams& out) {
    out.rest.resize(list.size());
    out.ks.resize(list.size());
    out.kd.resize(list.size());
    for (std::size_t q = 0; q < list.size(); ++q) {
      const auto s = static_cast<std::size_t>(list[q]);
      out.rest[q] = sp.rest_length[s];
      out.ks[q] = sp.ks[s];
      out.kd[q] = sp.kd[s];
    }
  };
  copy(plan.perm, plan.run_params);
  copy(plan.loose, plan.loose_params);
  // Bitwise comparisons: a broadcast of the same bits gives the same results as the loads.
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof(double)) == 0; };
  const SpringParams& p = plan.run_params;
  for (SpringRun& run : plan.runs) {
    const auto q0 = static_cast<std::size_t>(run.first);
    bool k_equal = true, rest_equal = true;
    for (std::size_t q = q0; q < q0 + static_cast<std::size_t>(run.length); ++q) {
      k_equal = k_equal && same(p.ks[q], p.ks[q0]) && same(p.kd[q], p.kd[q0]);
      rest_equal = rest_equal && same(p.rest[q], p.rest[q0]);
    }
    run.uniform = (k_equal ? kUniformK : 0) | (rest_equal ? kUniformRest : 0);
  }
}

namespace {

// The scalar kernel's coefficient c of the spring with parameters at index s, between vertices a
// and b, and d = x_a - x_b.
// The operations and their order are those of the vector kernel (bitwise equal results).
inline double spring_coefficient(const ParamPointers& sp, int s, int a, int b, const Columns3& X,
                                 const Columns3& V, double& dx, double& dy, double& dz) {
  dx = X.c[0][a] - X.c[0][b];
  dy = X.c[1][a] - X.c[1][b];
  dz = X.c[2][a] - X.c[2][b];
  const double len2 = dx * dx + dy * dy + dz * dz;
  if (!(len2 > 0.0)) return 0.0;  // zero-length spring: direction undefined, no force
  const double len = std::sqrt(len2);
  const double inv = 1.0 / len;
  const double rate = (V.c[0][a] - V.c[0][b]) * dx + (V.c[1][a] - V.c[1][b]) * dy +
                      (V.c[2][a] - V.c[2][b]) * dz;
  return -(sp.ks[s] * (len - sp.rest[s]) + sp.kd[s] * rate * inv) * inv;
}

// One spring of a run, scalar: f_a += c d, f_b -= c d.
inline void run_spring_scalar(const ParamPointers& sp, int s, int a, int b, const Columns3& X,
                              const Columns3& V, const MutColumns3& F) {
  double dx, dy, dz;
  const double c = spring_coefficient(sp, s, a, b, X, V, dx, dy, dz);
  const double gx = c * dx, gy = c * dy, gz = c * dz;
  F.c[0][a] += gx;
  F.c[1][a] += gy;
  F.c[2][a] += gz;
  F.c[0][b] -= gx;
  F.c[1][b] -= gy;
  F.c[2][b] -= gz;
}

void add_run_forces_scalar(const SpringRun* runs, int count, const ParamPointers& sp,
                           const Columns3& X, const Columns3& V, const MutColumns3& F) {
  for (int r = 0; r < count; ++r) {
    const SpringRun& run = runs[r];
    for (int k = 0; k < run.length; ++k) {
      run_spring_scalar(sp, run.first + k, run.a + k, run.a + run.d + k, X, V, F);
    }
  }
}

#ifdef ANIMKIT_RUNS_X86

// Four springs k..k+3 of a run: contributions g = c d per column (c as in spring_coefficient).
// Raw pointers of the kernel's inputs, copied into locals (so that force stores cannot be assumed
// to change them).
struct Raw {
  ParamPointers P;
  Columns3 X, V;
  MutColumns3 F;
};

namespace avx2 {
#define ANIMKIT_RUNS_TARGET __attribute__((target("avx2")))
#define ANIMKIT_RUNS_RSQRT 0
#include "cloth/kernels_runs_body.h"
#undef ANIMKIT_RUNS_TARGET
#undef ANIMKIT_RUNS_RSQRT
}  // namespace avx2

namespace avx512 {
#define ANIMKIT_RUNS_TARGET __attribute__((target("avx2,avx512f,avx512vl")))
#define ANIMKIT_RUNS_RSQRT 1
#include "cloth/kernels_runs_body.h"
#undef ANIMKIT_RUNS_TARGET
#undef ANIMKIT_RUNS_RSQRT
}  // namespace avx512

bool have_avx2() {
  static const bool yes = cpu_allows(CpuFeature::Avx2);
  return yes;
}

bool have_avx512() {
  static const bool yes = cpu_allows(CpuFeature::Avx512f) && cpu_allows(CpuFeature::Avx512vl);
  return yes;
}

#endif

}  // namespace

void add_run_forces(const SpringRun* runs, int count, const ParamPointers& p, const Columns3& x,
                    const Columns3& v, const MutColumns3& f) {
#ifdef ANIMKIT_RUNS_X86
  if (have_avx512()) {
    avx512::add_run_forces_vector(runs, count, p, x, v, f);
    return;
  }
  if (have_avx2()) {
    avx2::add_run_forces_vector(runs, count, p, x, v, f);
    return;
  }
#endif
  add_run_forces_scalar(runs, count, p, x, v, f);
}

void add_loose_forces(const int* list, int count, const ParamPointers& p, const Springs& sp,
                      const Columns3& x, const Columns3& v, const MutColumns3& f) {
  for (int q = 0; q < count; ++q) {
    const auto s = static_cast<std::size_t>(list[q]);
    run_spring_scalar(p, q, sp.a[s], sp.b[s], x, v, f);
  }
}

}  // namespace animkit::cloth::kernels
