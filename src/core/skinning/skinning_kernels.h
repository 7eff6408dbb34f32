// Internal helpers shared by the LBS and DQS kernels (not part of the public API): a per-call
// buffer that lives on the stack for small skeletons, the dispatch of the influence count k to
// compile-time constants so that the per-vertex loops unroll, and the one parallel row loop (with
// its AVX2 copy) that both run their per-vertex kernels in.
#pragma once

#include <array>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "common/cpu_features.h"
#include "common/error.h"
#include "skinning/skin_weights.h"

namespace animkit {
namespace skinning_detail {

/// `count` doubles, on the stack when count <= Capacity, else on the heap.
template <std::size_t Capacity>
class ScratchBuffer {
public:
  explicit ScratchBuffer(std::size_t count) {
    if (count > Capacity) heap_.resize(count);
    data_ = count > Capacity ? heap_.data() : stack_.data();
  }
  double* data() { return data_; }
  const double* data() const { return data_; }

private:
  std::array<double, Capacity> stack_;
  std::vector<double> heap_;
  double* data_ = nullptr;
};

/// Calls f(std::integral_constant<int, K>) for K = k when k is 1, 2, 3, 4, 6 or 8, and
/// f(std::integral_constant<int, 0>) (meaning: runtime k) otherwise.
template <typename F>
void dispatch_influences(Eigen::Index k, F&& f) {
  switch (k) {
    case 1: f(std::integral_constant<int, 1>()); break;
    case 2: f(std::integral_constant<int, 2>()); break;
    case 3: f(std::integral_constant<int, 3>()); break;
    case 4: f(std::integral_constant<int, 4>()); break;
    case 6: f(std::integral_constant<int, 6>()); break;
    case 8: f(std::integral_constant<int, 8>()); break;
    default: f(std::integral_constant<int, 0>()); break;
  }
}

// A #V by 3 array by pointer and strides (row-major Refs: (outerStride, 1); column-major:
// (1, outerStride)), so that the kernels run on plain pointers.
template <typename Scalar>
struct View {
  Scalar* data;
  Eigen::Index row_stride;
  Eigen::Index col_stride;
  Scalar& operator()(Eigen::Index i, int c) const { return data[i * row_stride + c * col_stride]; }
};

template <typename Ref>
auto view_of(Ref& r) {
  using Scalar = std::remove_reference_t<decltype(*r.data())>;
  const bool row_major = Ref::IsRowMajor;
  return View<Scalar>{r.data(), row_major ? r.outerStride() : 1, row_major ? 1 : r.outerStride()};
}

/// True when the core may use AVX2 and FMA (x86-64-v3; common/cpu_features.h): the kernels then
/// run a copy compiled for them.
inline bool cpu_has_avx2_fma() {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  static const bool has = cpu_allows(CpuFeature::Avx2) && cpu_allows(CpuFeature::Fma);
  return has;
#else
  return false;
#endif
}

/// Throws animkit::Error naming the array when the shapes of a skinning call do not fit.
inline void check_shapes(const char* what, Eigen::Index points, Eigen::Index idx_rows, Eigen::Index idx_cols,
                         Eigen::Index w_rows, Eigen::Index w_cols, Eigen::Index out_rows, std::size_t joints) {
  require(joints >= 1, what, ": no bone transforms");
  require(w_cols >= 1, "SkinWeights: ", w_cols, " components; at least one influence per vertex expected");
  require(w_rows == points, "SkinWeights: ", w_rows, " tuples for a mesh of ", points, " vertices");
  require(idx_rows == points, "SkinJointIndices: ", idx_rows, " tuples for a mesh of ", points, " vertices");
  require(idx_cols == w_cols, "SkinJointIndices has ", idx_cols, " components but SkinWeights has ", w_cols);
  require(out_rows == points, what, ": output has ", out_rows, " rows for ", points, " points");
}

/// Throws animkit::Error naming the vertex and slot of an index outside [0, joints).
[[noreturn]] inline void bad_index(const Eigen::Ref<const JointIndices>& indices, Eigen::Index vertex,
                                   std::size_t joints) {
  for (Eigen::Index s = 0; s < indices.cols(); ++s) {
    const int j = indices(vertex, s);
    if (j < 0 || static_cast<std::size_t>(j) >= joints)
      fail("SkinJointIndices: vertex ", vertex, " slot ", s, " names joint ", j, ", outside [0, ", joints, ")");
  }
  fail("SkinJointIndices: vertex ", vertex, " names an unknown joint");
}

/// What a per-vertex skinning kernel reads and writes: count rows of #V by 3 points p (and normals
/// n), k influences per row (joint indices idx and weights wts, row strides idx_stride and
/// w_stride), the kernel's packed per-joint table of njoints entries, and the outputs q (and qn).
template <typename In, typename Out>
struct SkinRows {
  Eigen::Index count = 0, k = 0;
  View<const In> p{nullptr, 0, 0}, n{nullptr, 0, 0};
  const int* idx = nullptr;
  Eigen::Index idx_stride = 0;
  const double* wts = nullptr;
  Eigen::Index w_stride = 0;
  const double* table = nullptr;
  unsigned njoints = 0;
  View<Out> q{nullptr, 0, 0}, qn{nullptr, 0, 0};
};

// The parallel loop over all rows; returns the lowest row with an unknown joint, or count. Vertex
// is a kernel type with `template <int K, bool WithNormals, bool Wide, class In, class Out> static
// bool apply(Eigen::Index i, const SkinRows<In, Out>&)` (K > 0: compile-time influence count,
// K == 0: runtime a.k; Wide: the copy compiled for AVX2, where 4-wide vector-extension values are
// registers (in the generic copy they are not: a kernel then uses plain loops the compiler
// vectorizes for the target); false when a joint index is outside [0, njoints)).
#define ANIMKIT_SKIN_ROWS_LOOP(WIDE)                                                              \
  const Eigen::Index count = a.count;                                                             \
  Eigen::Index bad = count;                                                                       \
  _Pragma("omp parallel for schedule(static) reduction(min : bad) if (count > 4096)")             \
  for (Eigen::Index i = 0; i < count; ++i) {                                                      \
    if (!Vertex::template apply<K, WithNormals, WIDE, In, Out>(i, a)) bad = i < bad ? i : bad;    \
  }                                                                                               \
  return bad;

template <class Vertex, int K, bool WithNormals, typename In, typename Out>
Eigen::Index skin_rows(const SkinRows<In, Out>& a) {
  ANIMKIT_SKIN_ROWS_LOOP(false)
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define ANIMKIT_SKIN_ROWS_AVX2 1
// The same loop compiled for AVX2 + FMA (x86-64-v3), chosen at run time when the CPU has them: the
// kernels' 4-wide vector-extension arithmetic becomes single AVX instructions and FMAs.
template <class Vertex, int K, bool WithNormals, typename In, typename Out>
__attribute__((target("avx2,fma"))) Eigen::Index skin_rows_avx2(const SkinRows<In, Out>& a) {
  ANIMKIT_SKIN_ROWS_LOOP(true)
}
#endif
#undef ANIMKIT_SKIN_ROWS_LOOP

/// Checks the shapes of a skinning call named `what` (points, indices, weights, out, and with
/// normals the normals in and out) against `joints` bone transforms; throws animkit::Error naming
/// the array that does not fit.
template <bool WithNormals, typename PIn, typename POut>
void check_call(const char* what, const PIn& points, const PIn* normals, const Eigen::Ref<const JointIndices>& indices,
                const Eigen::Ref<const JointWeights>& weights, const POut& out, const POut* out_normals,
                std::size_t joints) {
  check_shapes(what, points.rows(), indices.rows(), indices.cols(), weights.rows(), weights.cols(), out.rows(),
               joints);
  if (WithNormals) {
    require(normals->rows() == points.rows(), what, ": ", normals->rows(), " normals for ", points.rows(), " points");
    require(out_normals->rows() == points.rows(), what, ": output normals have ", out_normals->rows(), " rows for ",
            points.rows(), " points");
  }
}

/// Runs the kernel Vertex over every row of a checked call (see check_call) with its packed table
/// of `joints` entries: the influence count as a compile-time constant where dispatch_influences
/// has one, the AVX2 copy where the CPU has it. Throws animkit::Error naming the first vertex with
/// a joint index outside [0, joints).
template <class Vertex, bool WithNormals, typename PIn, typename POut>
void run_rows(const PIn& points, const PIn* normals, const Eigen::Ref<const JointIndices>& indices,
              const Eigen::Ref<const JointWeights>& weights, const double* table, std::size_t joints, POut& out,
              POut* out_normals) {
  using In = std::remove_const_t<std::remove_reference_t<decltype(*points.data())>>;
  using Out = std::remove_reference_t<decltype(*out.data())>;
  SkinRows<In, Out> a;
  a.count = points.rows();
  a.k = weights.cols();
  a.p = view_of(points);
  a.q = view_of(out);
  if constexpr (WithNormals) {
    a.n = view_of(*normals);
    a.qn = view_of(*out_normals);
  }
  a.idx = indices.data();
  a.idx_stride = indices.outerStride();
  a.wts = weights.data();
  a.w_stride = weights.outerStride();
  a.table = table;
  a.njoints = static_cast<unsigned>(joints);
  Eigen::Index bad = a.count;
  dispatch_influences(a.k, [&](auto kc) {
    constexpr int K = decltype(kc)::value;
#ifdef ANIMKIT_SKIN_ROWS_AVX2
    if (cpu_has_avx2_fma()) {
      bad = skin_rows_avx2<Vertex, K, WithNormals, In, Out>(a);
      return;
    }
#endif
    bad = skin_rows<Vertex, K, WithNormals, In, Out>(a);
  });
  if (bad < a.count) bad_index(indices, bad, joints);
}

}  // namespace skinning_detail
}  // namespace animkit
