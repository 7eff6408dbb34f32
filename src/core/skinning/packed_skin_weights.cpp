// Packed skinning weights and the LBS kernel that reads them (see packed_skin_weights.h).
#include "skinning/packed_skin_weights.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "common/error.h"
#include "skinning/dqs_simd.h"
#include "skinning/skinning_kernels.h"

namespace animkit {

void pack_skin_weights(const SkinWeights& weights, int joint_count, PackedSkinWeights& out) {
  require(joint_count >= 1 && joint_count <= 65536, "pack_skin_weights: joint_count ", joint_count,
          " outside [1, 65536]");
  const Eigen::Index n = weights.weights.rows();
  const Eigen::Index k = weights.weights.cols();
  require(k >= 1, "SkinWeights: ", k, " components; at least one influence per vertex expected");
  require(weights.indices.rows() == n && weights.indices.cols() == k, "SkinJointIndices: ", weights.indices.rows(),
          " by ", weights.indices.cols(), " for SkinWeights of ", n, " by ", k);
  out.vertices = n;
  out.influences = static_cast<int>(k);
  out.joint_count = joint_count;
  out.indices.resize(static_cast<std::size_t>(n * k));
  out.weights.resize(static_cast<std::size_t>(n * k));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index s = 0; s < k; ++s) {
      const int j = weights.indices(i, s);
      const double w = weights.weights(i, s);
      if (j < 0 || j >= joint_count)
        fail("SkinJointIndices: vertex ", i, " slot ", s, " names joint ", j, ", outside [0, ", joint_count, ")");
      if (!std::isfinite(w)) fail("SkinWeights: vertex ", i, " slot ", s, " is ", w);
      out.indices[static_cast<std::size_t>(i * k + s)] = static_cast<std::uint16_t>(j);
      out.weights[static_cast<std::size_t>(i * k + s)] = static_cast<float>(w);
    }
  }
}

PackedSkinWeights pack_skin_weights(const SkinWeights& weights, int joint_count) {
  PackedSkinWeights out;
  pack_skin_weights(weights, joint_count, out);
  return out;
}

namespace {

using skinning_detail::ScratchBuffer;

constexpr std::size_t kStackJoints = 256;

typedef double Vec4d __attribute__((vector_size(32)));
typedef float Vec8f __attribute__((vector_size(32)));
typedef float Vec4f __attribute__((vector_size(16)));

// D_j = M_j - I as 12 doubles per joint (row-major 3x4).
void pack_offsets(const Transforms& transforms, double* d) {
  for (std::size_t j = 0; j < transforms.size(); ++j) {
    const Eigen::Matrix4d& m = transforms[j].matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) d[12 * j + 4 * r + c] = m(r, c) - (r == c ? 1.0 : 0.0);
  }
}

// q_i = p_i + (sum_s w_s D_{j_s}) [p_i; 1] for vertices [0, count); K > 0 a compile-time influence
// count, K == 0 the runtime k. Indices were checked when packed. WIDE: the copy compiled for AVX2,
// which sums three 4-wide vector-extension rows; the generic copy sums a plain loop of 12 values
// that the compiler vectorizes for its target (4-wide values there are not registers: they lived
// on the stack and made it several times slower).
#define ANIMKIT_PACKED_LBS_BODY(WIDE)                                                            \
  const Eigen::Index k = K > 0 ? K : k_runtime;                                                  \
  _Pragma("omp parallel for schedule(static) if (count > 4096)")                                 \
  for (Eigen::Index i = 0; i < count; ++i) {                                                     \
    const std::uint16_t* vi = idx + i * k;                                                       \
    const float* vw = wts + i * k;                                                               \
    double r[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};                                         \
    if constexpr (WIDE) {                                                                        \
      Vec4d r0 = {0, 0, 0, 0}, r1 = {0, 0, 0, 0}, r2 = {0, 0, 0, 0};                             \
      for (Eigen::Index s = 0; s < k; ++s) {                                                     \
        const double w = static_cast<double>(vw[s]);                                             \
        const double* dj = d + 12 * static_cast<std::size_t>(vi[s]);                             \
        Vec4d a, b, c;                                                                           \
        std::memcpy(&a, dj, sizeof(a));                                                          \
        std::memcpy(&b, dj + 4, sizeof(b));                                                      \
        std::memcpy(&c, dj + 8, sizeof(c));                                                      \
        r0 += w * a;                                                                             \
        r1 += w * b;                                                                             \
        r2 += w * c;                                                                             \
      }                                                                                          \
      for (int c = 0; c < 4; ++c) {                                                              \
        r[c] = r0[c];                                                                            \
        r[4 + c] = r1[c];                                                                        \
        r[8 + c] = r2[c];                                                                        \
      }                                                                                          \
    } else {                                                                                     \
      for (Eigen::Index s = 0; s < k; ++s) {                                                     \
        const double w = static_cast<double>(vw[s]);                                             \
        const double* dj = d + 12 * static_cast<std::size_t>(vi[s]);                             \
        for (int c = 0; c < 12; ++c) r[c] += w * dj[c];                                          \
      }                                                                                          \
    }                                                                                            \
    const Scalar* pi = p + i * p_stride;                                                         \
    Scalar* qi = q + i * q_stride;                                                               \
    const double x = static_cast<double>(pi[0]);                                                 \
    const double y = static_cast<double>(pi[1]);                                                 \
    const double z = static_cast<double>(pi[2]);                                                 \
    qi[0] = static_cast<Scalar>(x + (r[0] * x + r[1] * y + r[2] * z + r[3]));                    \
    qi[1] = static_cast<Scalar>(y + (r[4] * x + r[5] * y + r[6] * z + r[7]));                    \
    qi[2] = static_cast<Scalar>(z + (r[8] * x + r[9] * y + r[10] * z + r[11]));                  \
  }

template <int K, typename Scalar>
void packed_rows(Eigen::Index count, Eigen::Index k_runtime, const Scalar* p, Eigen::Index p_stride,
                 const std::uint16_t* idx, const float* wts, const double* d, Scalar* q, Eigen::Index q_stride) {
  ANIMKIT_PACKED_LBS_BODY(false)
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define ANIMKIT_PACKED_LBS_AVX2 1
// The same loop compiled for AVX2 + FMA, chosen at run time when the CPU has them.
template <int K, typename Scalar>
__attribute__((target("avx2,fma"))) void packed_rows_avx2(Eigen::Index count, Eigen::Index k_runtime, const Scalar* p,
                                                           Eigen::Index p_stride, const std::uint16_t* idx,
                                                           const float* wts, const double* d, Scalar* q,
                                                           Eigen::Index q_stride) {
  ANIMKIT_PACKED_LBS_BODY(true)
}


// D_j = M_j - I for the float kernel: 16 floats per joint, its columns (x, y, z, 0) in the order
// linear column 0, 1, 2, translation, written bytewise into `bytes` (16 * #J floats).
void pack_offset_columns(const Transforms& transforms, unsigned char* bytes) {
  for (std::size_t j = 0; j < transforms.size(); ++j) {
    const Eigen::Matrix4d& m = transforms[j].matrix();
    float c[16];
    for (int col = 0; col < 4; ++col) {
      for (int r = 0; r < 3; ++r) c[4 * col + r] = static_cast<float>(m(r, col) - (r == col ? 1.0 : 0.0));
      c[4 * col + 3] = 0.0f;
    }
    std::memcpy(bytes + sizeof(c) * j, c, sizeof(c));
  }
}

// Float points, float arithmetic, AVX2 + FMA: per influence two 8-wide fused multiply-adds blend
// the columns (c0 | c1) and (c2 | c3) of D; then D [p; 1] = lo(T) + hi(T) with
// T = (x x x x y y y y) (c0 | c1) + (z z z z 1 1 1 1) (c2 | c3), and q = p + D [p; 1].
template <int K>
__attribute__((target("avx2,fma"))) void packed_rows_f32_avx2(Eigen::Index count, Eigen::Index k_runtime,
                                                               const float* p, Eigen::Index p_stride,
                                                               const std::uint16_t* idx, const float* wts,
                                                               const unsigned char* cols, float* q,
                                                               Eigen::Index q_stride) {
  const Eigen::Index k = K > 0 ? K : k_runtime;
#pragma omp parallel for schedule(static) if (count > 4096)
  for (Eigen::Index i = 0; i < count; ++i) {
    const std::uint16_t* vi = idx + i * k;
    const float* vw = wts + i * k;
    Vec8f a = {0, 0, 0, 0, 0, 0, 0, 0}, b = {0, 0, 0, 0, 0, 0, 0, 0};
    for (Eigen::Index s = 0; s < k; ++s) {
      const unsigned char* cj = cols + 64 * static_cast<std::size_t>(vi[s]);
      Vec8f ca, cb;
      std::memcpy(&ca, cj, sizeof(ca));
      std::memcpy(&cb, cj + 32, sizeof(cb));
      a += vw[s] * ca;
      b += vw[s] * cb;
    }
    const float* pi = p + i * p_stride;
    const float x = pi[0], y = pi[1], z = pi[2];
    const Vec8f xy = {x, x, x, x, y, y, y, y};
    const Vec8f z1 = {z, z, z, z, 1.0f, 1.0f, 1.0f, 1.0f};
    const Vec8f t = xy * a + z1 * b;
    const Vec4f lo = {t[0], t[1], t[2], t[3]};
    const Vec4f hi = {t[4], t[5], t[6], t[7]};
    const Vec4f d = lo + hi;
    float* qi = q + i * q_stride;
    qi[0] = x + d[0];
    qi[1] = y + d[1];
    qi[2] = z + d[2];
  }
}
#endif
#undef ANIMKIT_PACKED_LBS_BODY

// DQS of float points with packed weights, float arithmetic. `dq` holds 8 floats per joint (real
// w x y z, dual w x y z), written bytewise. The rigid motion of the normalized blend is written as
// in dual_quaternion_skinning.cpp, with s = 2 / |b0|^2 (no square root).
#define ANIMKIT_PACKED_DQS_BODY                                                                    \
  const Eigen::Index k = K > 0 ? K : k_runtime;                                                    \
  _Pragma("omp parallel for schedule(static) if (count > 4096)")                                   \
  for (Eigen::Index i = 0; i < count; ++i) {                                                       \
    const std::uint16_t* vi = idx + i * k;                                                         \
    const float* vw = wts + i * k;                                                                 \
    Eigen::Index pivot = 0;                                                                        \
    for (Eigen::Index s = 1; s < k; ++s) pivot = vw[s] > vw[pivot] ? s : pivot;                    \
    Vec8f pv;                                                                                      \
    std::memcpy(&pv, dq + 32 * static_cast<std::size_t>(vi[pivot]), sizeof(pv));                  \
    Vec8f b = {0, 0, 0, 0, 0, 0, 0, 0};                                                            \
    for (Eigen::Index s = 0; s < k; ++s) {                                                         \
      Vec8f a;                                                                                     \
      std::memcpy(&a, dq + 32 * static_cast<std::size_t>(vi[s]), sizeof(a));                       \
      const float dot = a[0] * pv[0] + a[1] * pv[1] + a[2] * pv[2] + a[3] * pv[3];                 \
      b += std::copysign(vw[s], dot) * a;                                                          \
    }                                                                                              \
    const float* pi = p + i * p_stride;                                                            \
    float* qi = q + i * q_stride;                                                                  \
    const float x = pi[0], y = pi[1], z = pi[2];                                                   \
    const float norm2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];                     \
    if (!(norm2 > 0.0f)) {                                                                         \
      qi[0] = x;                                                                                   \
      qi[1] = y;                                                                                   \
      qi[2] = z;                                                                                   \
      continue;                                                                                    \
    }                                                                                              \
    const float s2 = 2.0f / norm2;                                                                 \
    const float w0 = b[0], x0 = b[1], y0 = b[2], z0 = b[3];                                        \
    const float we = b[4], xe = b[5], ye = b[6], ze = b[7];                                        \
    const float cx = y0 * z - z0 * y + w0 * x;                                                     \
    const float cy = z0 * x - x0 * z + w0 * y;                                                     \
    const float cz = x0 * y - y0 * x + w0 * z;                                                     \
    qi[0] = x + s2 * (y0 * cz - z0 * cy + w0 * xe - we * x0 + y0 * ze - z0 * ye);                  \
    qi[1] = y + s2 * (z0 * cx - x0 * cz + w0 * ye - we * y0 + z0 * xe - x0 * ze);                  \
    qi[2] = z + s2 * (x0 * cy - y0 * cx + w0 * ze - we * z0 + x0 * ye - y0 * xe);                  \
  }

template <int K>
void packed_dqs_rows(Eigen::Index count, Eigen::Index k_runtime, const float* p, Eigen::Index p_stride,
                     const std::uint16_t* idx, const float* wts, const unsigned char* dq, float* q,
                     Eigen::Index q_stride) {
  ANIMKIT_PACKED_DQS_BODY
}

#undef ANIMKIT_PACKED_DQS_BODY

template <typename In, typename Out>
void packed_lbs(const In& points, const PackedSkinWeights& w, const Transforms& transforms, Out& out) {
  using Scalar = std::remove_const_t<std::remove_reference_t<decltype(*points.data())>>;
  require(!transforms.empty(), "linear_blend_skinning: no bone transforms");
  require(static_cast<int>(transforms.size()) == w.joint_count, "linear_blend_skinning: ", transforms.size(),
          " bone transforms for weights packed for ", w.joint_count, " joints");
  require(w.vertices == points.rows(), "SkinWeights: ", w.vertices, " tuples for a mesh of ", points.rows(),
          " vertices");
  require(out.rows() == points.rows(), "linear_blend_skinning: output has ", out.rows(), " rows for ", points.rows(),
          " points");
  require(w.influences >= 1 && w.indices.size() == static_cast<std::size_t>(w.vertices * w.influences) &&
              w.weights.size() == w.indices.size(),
          "PackedSkinWeights: inconsistent sizes");
  const Eigen::Index n = points.rows();
  const Eigen::Index k = w.influences;
#ifdef ANIMKIT_PACKED_LBS_AVX2
  if constexpr (std::is_same_v<Scalar, float>) {
    if (skinning_detail::cpu_has_avx2_fma()) {
      ScratchBuffer<8 * kStackJoints> cols(8 * transforms.size());  // 16 floats per joint
      unsigned char* bytes = reinterpret_cast<unsigned char*>(cols.data());
      pack_offset_columns(transforms, bytes);
      skinning_detail::dispatch_influences(k, [&](auto kc) {
        packed_rows_f32_avx2<decltype(kc)::value>(n, k, points.data(), points.outerStride(), w.indices.data(),
                                                  w.weights.data(), bytes, out.data(), out.outerStride());
      });
      return;
    }
  }
#endif
  ScratchBuffer<12 * kStackJoints> d(12 * transforms.size());
  pack_offsets(transforms, d.data());
  skinning_detail::dispatch_influences(k, [&](auto kc) {
    constexpr int K = decltype(kc)::value;
#ifdef ANIMKIT_PACKED_LBS_AVX2
    if (skinning_detail::cpu_has_avx2_fma()) {
      packed_rows_avx2<K, Scalar>(n, k, points.data(), points.outerStride(), w.indices.data(), w.weights.data(),
                                  d.data(), out.data(), out.outerStride());
      return;
    }
#endif
    packed_rows<K, Scalar>(n, k, points.data(), points.outerStride(), w.indices.data(), w.weights.data(), d.data(),
                           out.data(), out.outerStride());
  });
}

}  // namespace

void linear_blend_skinning(const Eigen::Ref<const RowPointsF>& points, const PackedSkinWeights& weights,
                           const Transforms& transforms, Eigen::Ref<RowPointsF> out) {
  packed_lbs(points, weights, transforms, out);
}

void linear_blend_skinning(const Eigen::Ref<const RowPoints>& points, const PackedSkinWeights& weights,
                           const Transforms& transforms, Eigen::Ref<RowPoints> out) {
  packed_lbs(points, weights, transforms, out);
}

void dual_quaternion_skinning(const Eigen::Ref<const RowPointsF>& points, const PackedSkinWeights& w,
                              const Transforms& transforms, Eigen::Ref<RowPointsF> out) {
  require(!transforms.empty(), "dual_quaternion_skinning: no bone transforms");
  require(static_cast<int>(transforms.size()) == w.joint_count, "dual_quaternion_skinning: ", transforms.size(),
          " bone transforms for weights packed for ", w.joint_count, " joints");
  require(w.vertices == points.rows(), "SkinWeights: ", w.vertices, " tuples for a mesh of ", points.rows(),
          " vertices");
  require(out.rows() == points.rows(), "dual_quaternion_skinning: output has ", out.rows(), " rows for ",
          points.rows(), " points");
  require(w.influences >= 1 && w.indices.size() == static_cast<std::size_t>(w.vertices * w.influences) &&
              w.weights.size() == w.indices.size(),
          "PackedSkinWeights: inconsistent sizes");
  const std::size_t joints = transforms.size();
  ScratchBuffer<8 * kStackJoints> dq64(8 * joints);  // 8 doubles per joint
  ScratchBuffer<4 * kStackJoints> buffer(4 * joints);  // 8 floats per joint
  unsigned char* dq = reinterpret_cast<unsigned char*>(buffer.data());
  for (std::size_t j = 0; j < joints; ++j) {
    const DualQuaternion d = dual_quaternion_from_transform(transforms[j], static_cast<int>(j));
    const double e[8] = {d.real.w(), d.real.x(), d.real.y(), d.real.z(), d.dual.w(), d.dual.x(), d.dual.y(), d.dual.z()};
    float f[8];
    for (int c = 0; c < 8; ++c) {
      dq64.data()[8 * j + c] = e[c];
      f[c] = static_cast<float>(e[c]);
    }
    std::memcpy(dq + sizeof(f) * j, f, sizeof(f));
  }
  const Eigen::Index n = points.rows();
  const Eigen::Index k = w.influences;
#ifdef ANIMKIT_DQS_SIMD
  if (skinning_detail::cpu_has_avx2_fma()) {
    // The per-pose sign table when it costs less than the per-influence dot products it replaces.
    float* sign = nullptr;
    if (joints <= dqs_simd::kSignTableJoints && joints * joints <= static_cast<std::size_t>(n * k)) {
      sign = dqs_simd::sign_storage<float>(joints * joints);
      dqs_simd::sign_table(dq64.data(), joints, sign);
    }
    const float* dqf = reinterpret_cast<const float*>(buffer.data());
    skinning_detail::dispatch_influences(k, [&](auto kc) {
      dqs_simd::packed_dqs_f32<decltype(kc)::value>(n, k, points.data(), points.outerStride(), w.indices.data(),
                                                    w.weights.data(), dqf, sign, joints, out.data(), out.outerStride());
    });
    return;
  }
#endif
  skinning_detail::dispatch_influences(k, [&](auto kc) {
    constexpr int K = decltype(kc)::value;
    packed_dqs_rows<K>(n, k, points.data(), points.outerStride(), w.indices.data(), w.weights.data(), dq,
                       out.data(), out.outerStride());
  });
}

}  // namespace animkit
