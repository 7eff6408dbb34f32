// Linear blend skinning kernels (see linear_blend_skinning.h).
#include "skinning/linear_blend_skinning.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "common/error.h"
#include "skinning/skinning_kernels.h"

namespace animkit {

namespace {

using skinning_detail::ScratchBuffer;
using skinning_detail::SkinRows;
using skinning_detail::View;
using skinning_detail::view_of;

constexpr std::size_t kStackJoints = 256;

/// Four doubles as one SIMD value (GCC/Clang vector extension).
typedef double Vec4d __attribute__((vector_size(32)));

// Packs D_j = M_j - I as 12 doubles per joint, row-major 3x4 (linear part minus I, translation).
void pack_offsets(const Transforms& transforms, double* d) {
  for (std::size_t j = 0; j < transforms.size(); ++j) {
    const Eigen::Matrix4d& m = transforms[j].matrix();
    double* dj = d + 12 * j;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) dj[4 * r + c] = m(r, c) - (r == c ? 1.0 : 0.0);
    }
  }
}

// Skins vertex i with the packed offsets D_j (a.table): K > 0 is a compile-time influence count,
// K == 0 the runtime a.k. Returns false if an index is outside [0, njoints) (that influence is
// skipped).
struct LbsVertex {
  template <int K, bool WithNormals, bool Wide, typename In, typename Out>
  __attribute__((always_inline)) static inline bool apply(Eigen::Index i, const SkinRows<In, Out>& a);
};

template <int K, bool WithNormals, bool Wide, typename In, typename Out>
__attribute__((always_inline)) inline bool LbsVertex::apply(Eigen::Index i, const SkinRows<In, Out>& a) {
  const Eigen::Index k = K > 0 ? K : a.k;
  const int* vi = a.idx + i * a.idx_stride;
  const double* vw = a.wts + i * a.w_stride;
  const double* d = a.table;
  const unsigned njoints = a.njoints;
  const View<const In>& p = a.p;
  const View<const In>& n = a.n;
  const View<Out>& q = a.q;
  const View<Out>& qn = a.qn;
  bool ok = true;
  // B = sum_s w_s D_j, 12 values (the 3x4 rows). In the AVX2 copy as three 4-wide vector-extension
  // rows (one FMA each per influence); in the generic copy as a plain loop of fixed length, which
  // the compiler vectorizes for its target (SSE2, NEON): there 4-wide values are not registers and
  // lived on the stack, several times slower. An unknown joint contributes nothing and is reported.
  double b[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  Vec4d r0 = {0, 0, 0, 0}, r1 = {0, 0, 0, 0}, r2 = {0, 0, 0, 0};  // the AVX2 copy's rows
  for (Eigen::Index s = 0; s < k; ++s) {
    const unsigned j_raw = static_cast<unsigned>(vi[s]);
    const bool known = j_raw < njoints;
    ok = ok && known;
    const double w = known ? vw[s] : 0.0;
    const double* dj = d + 12 * (known ? j_raw : 0u);
    if constexpr (Wide) {
      Vec4d ra, rb, rc;
      std::memcpy(&ra, dj, sizeof(ra));
      std::memcpy(&rb, dj + 4, sizeof(rb));
      std::memcpy(&rc, dj + 8, sizeof(rc));
      r0 += w * ra;
      r1 += w * rb;
      r2 += w * rc;
    } else {
      for (int c = 0; c < 12; ++c) b[c] += w * dj[c];
    }
  }
  if constexpr (Wide) {
    for (int c = 0; c < 4; ++c) {
      b[c] = r0[c];
      b[4 + c] = r1[c];
      b[8 + c] = r2[c];
    }
  }
  const double x = static_cast<double>(p(i, 0));
  const double y = static_cast<double>(p(i, 1));
  const double z = static_cast<double>(p(i, 2));
  q(i, 0) = static_cast<Out>(x + (b[0] * x + b[1] * y + b[2] * z + b[3]));
  q(i, 1) = static_cast<Out>(y + (b[4] * x + b[5] * y + b[6] * z + b[7]));
  q(i, 2) = static_cast<Out>(z + (b[8] * x + b[9] * y + b[10] * z + b[11]));
  if constexpr (WithNormals) {
    // Columns of A = I + B (linear part).
    const double a0[3] = {1.0 + b[0], b[4], b[8]};
    const double a1[3] = {b[1], 1.0 + b[5], b[9]};
    const double a2[3] = {b[2], b[6], 1.0 + b[10]};
    const double nx = static_cast<double>(n(i, 0));
    const double ny = static_cast<double>(n(i, 1));
    const double nz = static_cast<double>(n(i, 2));
    // cof(A) n = nx (a1 x a2) + ny (a2 x a0) + nz (a0 x a1).
    double r[3];
    r[0] = nx * (a1[1] * a2[2] - a1[2] * a2[1]) + ny * (a2[1] * a0[2] - a2[2] * a0[1]) +
           nz * (a0[1] * a1[2] - a0[2] * a1[1]);
    r[1] = nx * (a1[2] * a2[0] - a1[0] * a2[2]) + ny * (a2[2] * a0[0] - a2[0] * a0[2]) +
           nz * (a0[2] * a1[0] - a0[0] * a1[2]);
    r[2] = nx * (a1[0] * a2[1] - a1[1] * a2[0]) + ny * (a2[0] * a0[1] - a2[1] * a0[0]) +
           nz * (a0[0] * a1[1] - a0[1] * a1[0]);
    const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double inv = len > 0.0 ? 1.0 / len : 0.0;
    qn(i, 0) = static_cast<Out>(r[0] * inv);
    qn(i, 1) = static_cast<Out>(r[1] * inv);
    qn(i, 2) = static_cast<Out>(r[2] * inv);
  }
  return ok;
}

template <bool WithNormals, typename PIn, typename POut>
void lbs(const PIn& points, const PIn* normals, const Eigen::Ref<const JointIndices>& indices,
         const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms, POut& out, POut* out_normals) {
  skinning_detail::check_call<WithNormals>("linear_blend_skinning", points, normals, indices, weights, out,
                                           out_normals, transforms.size());
  ScratchBuffer<12 * kStackJoints> d(12 * transforms.size());
  pack_offsets(transforms, d.data());
  skinning_detail::run_rows<LbsVertex, WithNormals>(points, normals, indices, weights, d.data(), transforms.size(),
                                                    out, out_normals);
}

}  // namespace

void linear_blend_skinning(const Eigen::Ref<const Points>& points, const Eigen::Ref<const JointIndices>& indices,
                           const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                           Eigen::Ref<Points> out) {
  lbs<false>(points, static_cast<const Eigen::Ref<const Points>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<Points>*>(nullptr));
}

void linear_blend_skinning(const Eigen::Ref<const RowPoints>& points, const Eigen::Ref<const JointIndices>& indices,
                           const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                           Eigen::Ref<RowPoints> out) {
  lbs<false>(points, static_cast<const Eigen::Ref<const RowPoints>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<RowPoints>*>(nullptr));
}

void linear_blend_skinning(const Eigen::Ref<const RowPointsF>& points, const Eigen::Ref<const JointIndices>& indices,
                           const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                           Eigen::Ref<RowPointsF> out) {
  lbs<false>(points, static_cast<const Eigen::Ref<const RowPointsF>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<RowPointsF>*>(nullptr));
}

void linear_blend_skinning(const Eigen::Ref<const RowPoints>& points, const Eigen::Ref<const RowPoints>& normals,
                           const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                           const Transforms& transforms, Eigen::Ref<RowPoints> out, Eigen::Ref<RowPoints> out_normals) {
  lbs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

void linear_blend_skinning(const Eigen::Ref<const RowPointsF>& points, const Eigen::Ref<const RowPointsF>& normals,
                           const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                           const Transforms& transforms, Eigen::Ref<RowPointsF> out,
                           Eigen::Ref<RowPointsF> out_normals) {
  lbs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

void linear_blend_skinning(const Eigen::Ref<const Points>& points, const Eigen::Ref<const Points>& normals,
                           const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                           const Transforms& transforms, Eigen::Ref<Points> out, Eigen::Ref<Points> out_normals) {
  lbs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

Points linear_blend_skinning(const Eigen::Ref<const Points>& points, const SkinWeights& weights,
                             const Transforms& transforms) {
  Points out(points.rows(), 3);
  linear_blend_skinning(points, weights.indices, weights.weights, transforms, out);
  return out;
}

Points linear_blend_skinning_dense(const Eigen::Ref<const Points>& points, const Eigen::Ref<const Eigen::MatrixXd>& weights,
                                   const Transforms& transforms) {
  require(weights.rows() == points.rows(), "linear_blend_skinning_dense: weights have ", weights.rows(),
          " rows for ", points.rows(), " points");
  require(weights.cols() == static_cast<Eigen::Index>(transforms.size()), "linear_blend_skinning_dense: weights have ",
          weights.cols(), " columns for ", transforms.size(), " bone transforms");
  Points out = Points::Zero(points.rows(), 3);
  for (std::size_t j = 0; j < transforms.size(); ++j) {
    const Eigen::Matrix3d r = transforms[j].linear();
    const Eigen::RowVector3d t = transforms[j].translation().transpose();
    // (M_j p_i)^T for all i: P R^T + 1 t^T, weighted by column j.
    out.noalias() += weights.col(static_cast<Eigen::Index>(j)).asDiagonal() *
                     ((points * r.transpose()).rowwise() + t);
  }
  return out;
}

}  // namespace animkit
