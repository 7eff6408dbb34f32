// Dual-quaternion skinning kernels (see dual_quaternion_skinning.h).
#include "skinning/dual_quaternion_skinning.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "common/error.h"
#include "skinning/dqs_simd.h"
#include "skinning/skinning_kernels.h"

namespace animkit {

namespace {

using skinning_detail::ScratchBuffer;
using skinning_detail::SkinRows;
using skinning_detail::View;
using skinning_detail::view_of;

constexpr std::size_t kStackJoints = 256;
constexpr double kRigidTolerance = 1e-6;

/// Four doubles as one SIMD value (GCC/Clang vector extension).
typedef double Vec4d __attribute__((vector_size(32)));

// Packs each joint's dual quaternion as 8 doubles: w x y z of the real part, then of the dual part.
void pack_dual_quaternions(const Transforms& transforms, double* dq) {
  for (std::size_t j = 0; j < transforms.size(); ++j) {
    const DualQuaternion d = dual_quaternion_from_transform(transforms[j], static_cast<int>(j));
    double* o = dq + 8 * j;
    o[0] = d.real.w();
    o[1] = d.real.x();
    o[2] = d.real.y();
    o[3] = d.real.z();
    o[4] = d.dual.w();
    o[5] = d.dual.x();
    o[6] = d.dual.y();
    o[7] = d.dual.z();
  }
}

// Skins vertex i with the packed dual quaternions (a.table; K > 0: compile-time influence count;
// K == 0: runtime a.k). Returns false if an index is outside [0, njoints).
struct DqsVertex {
  template <int K, bool WithNormals, bool Wide, typename In, typename Out>
  __attribute__((always_inline)) static inline bool apply(Eigen::Index i, const SkinRows<In, Out>& a);
};

template <int K, bool WithNormals, bool Wide, typename In, typename Out>
__attribute__((always_inline)) inline bool DqsVertex::apply(Eigen::Index i, const SkinRows<In, Out>& a) {
  const Eigen::Index k = K > 0 ? K : a.k;
  const int* vi = a.idx + i * a.idx_stride;
  const double* vw = a.wts + i * a.w_stride;
  const double* dq = a.table;
  const unsigned njoints = a.njoints;
  const View<const In>& p = a.p;
  const View<const In>& n = a.n;
  const View<Out>& q = a.q;
  const View<Out>& qn = a.qn;
  // Pivot: the influence of largest weight.
  Eigen::Index pivot = 0;
  for (Eigen::Index s = 1; s < k; ++s) pivot = vw[s] > vw[pivot] ? s : pivot;
  const unsigned jp = static_cast<unsigned>(vi[pivot]);
  if (jp >= njoints) return false;
  bool ok = true;
  // Blend of the sign-corrected dual quaternions (real w x y z, dual w x y z). In the AVX2 copy as
  // two 4-wide vector-extension values; in the generic copy as plain loops of fixed length, which
  // the compiler vectorizes for its target (4-wide values there are not registers: they lived on
  // the stack and made it several times slower). The sign correction is branch-free: random
  // hemispheres would defeat the branch predictor.
  double b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  if constexpr (Wide) {
    Vec4d pivot_real;
    std::memcpy(&pivot_real, dq + 8 * jp, sizeof(pivot_real));
    Vec4d real = {0, 0, 0, 0}, dual = {0, 0, 0, 0};
    for (Eigen::Index s = 0; s < k; ++s) {
      const unsigned j_raw = static_cast<unsigned>(vi[s]);
      const bool known = j_raw < njoints;
      ok = ok && known;
      const double* qj = dq + 8 * (known ? j_raw : 0u);
      Vec4d qa, qe;
      std::memcpy(&qa, qj, sizeof(qa));
      std::memcpy(&qe, qj + 4, sizeof(qe));
      const Vec4d prod = qa * pivot_real;
      const double dot = prod[0] + prod[1] + prod[2] + prod[3];
      const double w = known ? std::copysign(vw[s], dot) : 0.0;
      real += w * qa;
      dual += w * qe;
    }
    for (int c = 0; c < 4; ++c) {
      b[c] = real[c];
      b[4 + c] = dual[c];
    }
  } else {
    const double* pr = dq + 8 * jp;
    for (Eigen::Index s = 0; s < k; ++s) {
      const unsigned j_raw = static_cast<unsigned>(vi[s]);
      const bool known = j_raw < njoints;
      ok = ok && known;
      const double* qj = dq + 8 * (known ? j_raw : 0u);
      const double dot = qj[0] * pr[0] + qj[1] * pr[1] + qj[2] * pr[2] + qj[3] * pr[3];
      const double w = known ? std::copysign(vw[s], dot) : 0.0;
      for (int c = 0; c < 8; ++c) b[c] += w * qj[c];
    }
  }
  const double x = static_cast<double>(p(i, 0));
  const double y = static_cast<double>(p(i, 1));
  const double z = static_cast<double>(p(i, 2));
  // c = b / |b0| is the normalized blend; its rigid motion is written with s = 1 / |b0|^2 so that
  // no square root is needed: rotation p + 2 s v0 x (v0 x p + w0 p), translation
  // 2 s (w0 ve - we v0 + v0 x ve), with (w0, v0), (we, ve) the unnormalized real and dual parts.
  const double norm2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
  if (!(norm2 > 0.0)) {
    q(i, 0) = static_cast<Out>(x);
    q(i, 1) = static_cast<Out>(y);
    q(i, 2) = static_cast<Out>(z);
    if constexpr (WithNormals) {
      for (int c = 0; c < 3; ++c) qn(i, c) = static_cast<Out>(n(i, c));
    }
    return ok;
  }
  const double s2 = 2.0 / norm2;
  const double w0 = b[0], x0 = b[1], y0 = b[2], z0 = b[3];
  const double we = b[4], xe = b[5], ye = b[6], ze = b[7];
  const double cx = y0 * z - z0 * y + w0 * x;
  const double cy = z0 * x - x0 * z + w0 * y;
  const double cz = x0 * y - y0 * x + w0 * z;
  const double rx = x + s2 * (y0 * cz - z0 * cy);
  const double ry = y + s2 * (z0 * cx - x0 * cz);
  const double rz = z + s2 * (x0 * cy - y0 * cx);
  const double tx = s2 * (w0 * xe - we * x0 + y0 * ze - z0 * ye);
  const double ty = s2 * (w0 * ye - we * y0 + z0 * xe - x0 * ze);
  const double tz = s2 * (w0 * ze - we * z0 + x0 * ye - y0 * xe);
  q(i, 0) = static_cast<Out>(rx + tx);
  q(i, 1) = static_cast<Out>(ry + ty);
  q(i, 2) = static_cast<Out>(rz + tz);
  if constexpr (WithNormals) {
    const double nx = static_cast<double>(n(i, 0));
    const double ny = static_cast<double>(n(i, 1));
    const double nz = static_cast<double>(n(i, 2));
    const double ex = y0 * nz - z0 * ny + w0 * nx;
    const double ey = z0 * nx - x0 * nz + w0 * ny;
    const double ez = x0 * ny - y0 * nx + w0 * nz;
    const double mx = nx + s2 * (y0 * ez - z0 * ey);
    const double my = ny + s2 * (z0 * ex - x0 * ez);
    const double mz = nz + s2 * (x0 * ey - y0 * ex);
    const double nl = std::sqrt(mx * mx + my * my + mz * mz);
    const double ninv = nl > 0.0 ? 1.0 / nl : 0.0;
    qn(i, 0) = static_cast<Out>(mx * ninv);
    qn(i, 1) = static_cast<Out>(my * ninv);
    qn(i, 2) = static_cast<Out>(mz * ninv);
  }
  return ok;
}

template <bool WithNormals, typename PIn, typename POut>
void dqs(const PIn& points, const PIn* normals, const Eigen::Ref<const JointIndices>& indices,
         const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms, POut& out, POut* out_normals) {
  skinning_detail::check_call<WithNormals>("dual_quaternion_skinning", points, normals, indices, weights, out,
                                           out_normals, transforms.size());
  ScratchBuffer<8 * kStackJoints> dq(8 * transforms.size());
  pack_dual_quaternions(transforms, dq.data());
#ifdef ANIMKIT_DQS_SIMD
  if (!WithNormals && skinning_detail::cpu_has_avx2_fma()) {
    // Blend per vertex, rigid motion 4 vertices at a time (skinning/dqs_simd.h); the per-pose sign
    // table when it costs less than the per-influence dot products it replaces.
    const std::size_t joints = transforms.size();
    double* sign = nullptr;
    if (joints <= dqs_simd::kSignTableJoints &&
        joints * joints <= static_cast<std::size_t>(points.rows() * weights.cols())) {
      sign = dqs_simd::sign_storage<double>(joints * joints);
      dqs_simd::sign_table(dq.data(), joints, sign);
    }
    const auto p = view_of(points);
    const auto q = view_of(out);
    Eigen::Index bad = points.rows();
    skinning_detail::dispatch_influences(weights.cols(), [&](auto kc) {
      bad = dqs_simd::dqs_f64<decltype(kc)::value>(points.rows(), weights.cols(), p, indices.data(),
                                                   indices.outerStride(), weights.data(), weights.outerStride(),
                                                   dq.data(), sign, joints, q);
    });
    if (bad < points.rows()) skinning_detail::bad_index(indices, bad, transforms.size());
    return;
  }
#endif
  skinning_detail::run_rows<DqsVertex, WithNormals>(points, normals, indices, weights, dq.data(), transforms.size(),
                                                    out, out_normals);
}

}  // namespace

DualQuaternion dual_quaternion_from_transform(const Transform& m, int joint) {
  const Mat3 r = m.linear();
  const double orth = (r.transpose() * r - Mat3::Identity()).norm();
  require(m.matrix().allFinite() && orth <= kRigidTolerance && r.determinant() > 0.0,
          "dual quaternion skinning: the bone matrix of joint ", joint, " is not rigid (|R^T R - I| = ", orth,
          ", det R = ", r.determinant(), ")");
  DualQuaternion d;
  d.real = Quat(r).normalized();
  const Vec3 t = m.translation();
  d.dual = Quat(0.0, t.x(), t.y(), t.z()) * d.real;
  d.dual.coeffs() *= 0.5;
  return d;
}

Transform transform_from_dual_quaternion(const DualQuaternion& dq) {
  const double len = dq.real.norm();
  require(len > 0.0, "transform_from_dual_quaternion: the real part is zero");
  const Quat q0(dq.real.coeffs() / len);
  const Quat qe(dq.dual.coeffs() / len);
  // t = 2 qe q0^*.
  const Quat t = qe * q0.conjugate();
  Transform m = Transform::Identity();
  m.linear() = q0.toRotationMatrix();
  m.translation() = 2.0 * t.vec();
  return m;
}

void dual_quaternion_skinning(const Eigen::Ref<const Points>& points, const Eigen::Ref<const JointIndices>& indices,
                              const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                              Eigen::Ref<Points> out) {
  dqs<false>(points, static_cast<const Eigen::Ref<const Points>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<Points>*>(nullptr));
}

void dual_quaternion_skinning(const Eigen::Ref<const RowPoints>& points, const Eigen::Ref<const JointIndices>& indices,
                              const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                              Eigen::Ref<RowPoints> out) {
  dqs<false>(points, static_cast<const Eigen::Ref<const RowPoints>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<RowPoints>*>(nullptr));
}

void dual_quaternion_skinning(const Eigen::Ref<const RowPointsF>& points, const Eigen::Ref<const JointIndices>& indices,
                              const Eigen::Ref<const JointWeights>& weights, const Transforms& transforms,
                              Eigen::Ref<RowPointsF> out) {
  dqs<false>(points, static_cast<const Eigen::Ref<const RowPointsF>*>(nullptr), indices, weights, transforms, out,
             static_cast<Eigen::Ref<RowPointsF>*>(nullptr));
}

void dual_quaternion_skinning(const Eigen::Ref<const Points>& points, const Eigen::Ref<const Points>& normals,
                              const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                              const Transforms& transforms, Eigen::Ref<Points> out, Eigen::Ref<Points> out_normals) {
  dqs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

void dual_quaternion_skinning(const Eigen::Ref<const RowPoints>& points, const Eigen::Ref<const RowPoints>& normals,
                              const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                              const Transforms& transforms, Eigen::Ref<RowPoints> out,
                              Eigen::Ref<RowPoints> out_normals) {
  dqs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

void dual_quaternion_skinning(const Eigen::Ref<const RowPointsF>& points, const Eigen::Ref<const RowPointsF>& normals,
                              const Eigen::Ref<const JointIndices>& indices, const Eigen::Ref<const JointWeights>& weights,
                              const Transforms& transforms, Eigen::Ref<RowPointsF> out,
                              Eigen::Ref<RowPointsF> out_normals) {
  dqs<true>(points, &normals, indices, weights, transforms, out, &out_normals);
}

Points dual_quaternion_skinning(const Eigen::Ref<const Points>& points, const SkinWeights& weights,
                                const Transforms& transforms) {
  Points out(points.rows(), 3);
  dual_quaternion_skinning(points, weights.indices, weights.weights, transforms, out);
  return out;
}

}  // namespace animkit
