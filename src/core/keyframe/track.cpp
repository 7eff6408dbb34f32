#include "keyframe/track.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#endif

#include "common/cpu_features.h"
#include "common/error.h"
#include "keyframe/bezier.h"
#include "keyframe/tangents.h"

namespace animkit {

namespace {

/// sum_j st.weight[j] * p[st.index[j]][d] for key-major values of dimension dim.
inline double apply_stencil(const TangentStencil& st, const double* values, int dim, int d) {
  double m = 0.0;
  for (int j = 0; j < st.count; ++j) {
    m += st.weight[j] * values[static_cast<std::size_t>(st.index[j]) * dim + d];
  }
  return m;
}

}  // namespace

KeyframeTrack::KeyframeTrack(int dimension, Interpolation mode)
    : dim_(dimension), default_mode_(mode) {
  require(dimension >= 1, "KeyframeTrack: dimension = ", dimension, " must be >= 1");
}

KeyframeTrack::KeyframeTrack(const Eigen::Ref<const Eigen::VectorXd>& times,
                             const Eigen::Ref<const Eigen::MatrixXd>& values, Interpolation mode)
    : KeyframeTrack(static_cast<int>(values.cols()), mode) {
  require(times.size() == values.rows(), "KeyframeTrack: ", times.size(), " key times but ",
          values.rows(), " rows of key values");
  validate_key_times(times, "KeyframeTrack");
  for (Eigen::Index k = 0; k < times.size(); ++k) add_key(times[k], values.row(k).transpose());
}

void KeyframeTrack::check_key(int k, const char* what) const {
  require(k >= 0 && k < key_count(), "KeyframeTrack::", what, ": key index ", k,
          " out of range [0, ", key_count(), ")");
}

void KeyframeTrack::check_value(const Eigen::Ref<const Eigen::VectorXd>& value, const char* what,
                                const char* name) const {
  require(value.size() == dim_, "KeyframeTrack::", what, ": ", name, " has ", value.size(),
          " components, the track has dimension ", dim_);
  for (Eigen::Index d = 0; d < value.size(); ++d) {
    require(std::isfinite(value[d]), "KeyframeTrack::", what, ": ", name, "[", d, "] = ", value[d],
            " is not finite");
  }
}

double KeyframeTrack::key_time(int k) const {
  check_key(k, "key_time");
  return times_[k];
}

Eigen::Map<const Eigen::VectorXd> KeyframeTrack::key_value(int k) const {
  check_key(k, "key_value");
  return Eigen::Map<const Eigen::VectorXd>(value_ptr(k), dim_);
}

Eigen::Map<const Eigen::VectorXd> KeyframeTrack::key_times() const {
  return Eigen::Map<const Eigen::VectorXd>(times_.data(), key_count());
}

int KeyframeTrack::add_key(double time, const Eigen::Ref<const Eigen::VectorXd>& value) {
  const int k = key_count();
  require(std::isfinite(time), "KeyframeTrack::add_key: key ", k, " time ", time,
          " is not finite");
  if (k > 0) {
    require(time > times_.back(), "KeyframeTrack::add_key: key times must be strictly increasing, but key ",
            k, " at t = ", time, " is not after key ", k - 1, " at t = ", times_.back());
  }
  check_value(value, "add_key", "value");
  if (k > 0) inv_duration_.push_back(1.0 / (time - times_.back()));
  times_.push_back(time);
  for (int d = 0; d < dim_; ++d) {
    values_.push_back(value[d]);
    in_tangent_.push_back(0.0);
    out_tangent_.push_back(0.0);
    left_handle_value_.push_back(0.0);
    right_handle_value_.push_back(0.0);
  }
  has_handles_.push_back(0);
  left_handle_time_.push_back(time);
  right_handle_time_.push_back(time);
  modes_.push_back(default_mode_);
  tcb_.push_back(default_tcb_);
  return k;
}

int KeyframeTrack::add_key(double time, double value) {
  require(dim_ == 1, "KeyframeTrack::add_key: a scalar value needs a track of dimension 1, this one has ",
          dim_);
  Eigen::Matrix<double, 1, 1> v;
  v[0] = value;
  return add_key(time, v);
}

void KeyframeTrack::set_key_value(int k, const Eigen::Ref<const Eigen::VectorXd>& value) {
  check_key(k, "set_key_value");
  check_value(value, "set_key_value", "value");
  for (int d = 0; d < dim_; ++d) values_[static_cast<std::size_t>(k) * dim_ + d] = value[d];
}

void KeyframeTrack::set_interpolation(int k, Interpolation mode) {
  check_key(k, "set_interpolation");
  modes_[k] = mode;
}

void KeyframeTrack::set_interpolation(Interpolation mode) {
  default_mode_ = mode;
  for (auto& m : modes_) m = mode;
}

Interpolation KeyframeTrack::interpolation(int k) const {
  check_key(k, "interpolation");
  return modes_[k];
}

void KeyframeTrack::set_tangents(int k, const Eigen::Ref<const Eigen::VectorXd>& in,
                                 const Eigen::Ref<const Eigen::VectorXd>& out) {
  check_key(k, "set_tangents");
  check_value(in, "set_tangents", "in tangent");
  check_value(out, "set_tangents", "out tangent");
  for (int d = 0; d < dim_; ++d) {
    in_tangent_[static_cast<std::size_t>(k) * dim_ + d] = in[d];
    out_tangent_[static_cast<std::size_t>(k) * dim_ + d] = out[d];
  }
}

void KeyframeTrack::set_tangent(int k, const Eigen::Ref<const Eigen::VectorXd>& tangent) {
  set_tangents(k, tangent, tangent);
}

Eigen::Map<const Eigen::VectorXd> KeyframeTrack::in_tangent(int k) const {
  check_key(k, "in_tangent");
  return Eigen::Map<const Eigen::VectorXd>(in_tangent_.data() + static_cast<std::size_t>(k) * dim_,
                                           dim_);
}

Eigen::Map<const Eigen::VectorXd> KeyframeTrack::out_tangent(int k) const {
  check_key(k, "out_tangent");
  return Eigen::Map<const Eigen::VectorXd>(out_tangent_.data() + static_cast<std::size_t>(k) * dim_,
                                           dim_);
}

void KeyframeTrack::set_handles(int k, double left_time,
                                const Eigen::Ref<const Eigen::VectorXd>& left_value,
                                double right_time,
                                const Eigen::Ref<const Eigen::VectorXd>& right_value) {
  check_key(k, "set_handles");
  require(std::isfinite(left_time) && left_time <= times_[k], "KeyframeTrack::set_handles: key ", k,
          " left handle time ", left_time, " must be finite and <= the key time ", times_[k]);
  require(std::isfinite(right_time) && right_time >= times_[k], "KeyframeTrack::set_handles: key ", k,
          " right handle time ", right_time, " must be finite and >= the key time ", times_[k]);
  check_value(left_value, "set_handles", "left handle value");
  check_value(right_value, "set_handles", "right handle value");
  has_handles_[k] = 1;
  left_handle_time_[k] = left_time;
  right_handle_time_[k] = right_time;
  for (int d = 0; d < dim_; ++d) {
    left_handle_value_[static_cast<std::size_t>(k) * dim_ + d] = left_value[d];
    right_handle_value_[static_cast<std::size_t>(k) * dim_ + d] = right_value[d];
  }
}

void KeyframeTrack::set_tcb(int k, const TCB& tcb) {
  check_key(k, "set_tcb");
  validate_tcb(tcb, k, "KeyframeTrack::set_tcb");
  tcb_[k] = tcb;
}

void KeyframeTrack::set_tcb(const TCB& tcb) {
  validate_tcb(tcb, -1, "KeyframeTrack::set_tcb (all keys)");
  default_tcb_ = tcb;
  for (auto& x : tcb_) x = tcb;
}

TCB KeyframeTrack::tcb(int k) const {
  check_key(k, "tcb");
  return tcb_[k];
}

void KeyframeTrack::set_extrapolation(Extrapolation before, Extrapolation after) {
  before_ = before;
  after_ = after;
}

void KeyframeTrack::evaluate(double t, Eigen::Ref<Eigen::VectorXd> out) const {
  require(out.size() == dim_, "KeyframeTrack::evaluate: output has ", out.size(),
          " components, the track has dimension ", dim_);
  int hint = hint_.get();
  evaluate_into(t, out.data(), 1, hint);
  hint_.set(hint);
}

Eigen::VectorXd KeyframeTrack::evaluate(double t) const {
  Eigen::VectorXd out(dim_);
  evaluate(t, out);
  return out;
}

double KeyframeTrack::evaluate_scalar(double t) const {
  require(dim_ == 1, "KeyframeTrack::evaluate_scalar: the track has dimension ", dim_,
          ", not 1");
  double out;
  int hint = hint_.get();
  evaluate_into(t, &out, 1, hint);
  hint_.set(hint);
  return out;
}

struct KeyframeTrack::Segment {
  int k = 0;
  double t0 = 0.0, t1 = 0.0, h = 1.0, inv_h = 1.0;
  Interpolation mode = Interpolation::Linear;
  TangentStencil st0, st1;  // Catmull-Rom / Kochanek-Bartels tangents at k and k+1
};

inline void KeyframeTrack::setup_segment(int k, Segment& seg) const {
  const int n = key_count();
  seg.k = k;
  seg.t0 = times_[k];
  seg.t1 = times_[k + 1];
  seg.h = seg.t1 - seg.t0;
  seg.inv_h = inv_duration_[k];
  seg.mode = modes_[k];
  if (seg.mode == Interpolation::CatmullRom) {
    seg.st0 = catmull_rom_tangent(times_.data(), n, k, cyclic());
    seg.st1 = catmull_rom_tangent(times_.data(), n, k + 1, cyclic());
  } else if (seg.mode == Interpolation::KochanekBartels) {
    seg.st0 = kochanek_bartels_tangent(times_.data(), n, k, tcb_[k], TangentSide::Outgoing, cyclic());
    seg.st1 = kochanek_bartels_tangent(times_.data(), n, k + 1, tcb_[k + 1], TangentSide::Incoming,
                                       cyclic());
  }
}

inline void KeyframeTrack::cubic_coefficients(const Segment& seg, int d, double c[4]) const {
  const double p0 = value_ptr(seg.k)[d];
  const double p1 = value_ptr(seg.k + 1)[d];
  c[0] = p0;
  c[1] = c[2] = c[3] = 0.0;
  double a, b;  // h m0 and h m1: the end slopes per unit segment parameter
  switch (seg.mode) {
    case Interpolation::Constant:
      return;
    case Interpolation::Linear:
      c[1] = p1 - p0;
      return;
    case Interpolation::Hermite:
      a = seg.h * out_tangent_[static_cast<std::size_t>(seg.k) * dim_ + d];
      b = seg.h * in_tangent_[static_cast<std::size_t>(seg.k + 1) * dim_ + d];
      break;
    default:
      a = seg.h * apply_stencil(seg.st0, values_.data(), dim_, d);
      b = seg.h * apply_stencil(seg.st1, values_.data(), dim_, d);
      break;
  }
  // The cubic Hermite basis (hermite.h) regrouped by powers of s.
  c[1] = a;
  c[2] = 3.0 * (p1 - p0) - 2.0 * a - b;
  c[3] = 2.0 * (p0 - p1) + a + b;
}

/// The table evaluate_batch builds once per call (see its comment in track.h).
///  - grid: `cells` cells of width 1 / scale over [t_first, t_last); cell c holds the segment that
///    contains the cell's start; a time in the cell lies in one of segments lo .. lo + span.
///  - knots: the key times padded with `span` + 1 times +inf, so that the comparisons run past the
///    last key without bounds checks.
///  - records: `record` doubles per segment k: t_k, 1 / h_k, then the check interval [lo, hi) (t_k
///    and t_{k+1}; lo = +inf on Bezier segments, which take the per-time path), then the cubic
///    coefficients c0..c3 of each component (cubic_coefficients: the ones evaluate() uses).
struct KeyframeTrack::BatchTable {
  double t_first = 0.0, t_last = 0.0, scale = 0.0;
  int cells = 0, span = 0, record = 0;
  std::vector<int> grid;
  std::vector<double> knots;
  std::vector<double> records;
  const double* rec = nullptr;  // records' first one, 64-byte aligned inside `records`
  bool stream = false;          // outputs far larger than the caches: non-temporal stores
  std::vector<char> bezier;
};

namespace {

/// Segment k of a time t in [t_first, t_last) from the table's grid: the cell's first segment, then
/// `span` branch-free comparisons (a binary search over the cell's segments for wide cells), checked
/// against the segment's ends (rounding at a cell edge falls back to a full binary search).
template <typename Table>
inline int table_segment(const Table& tb, int n, double t) {
  const int cell = std::min(static_cast<int>((t - tb.t_first) * tb.scale), tb.cells - 1);
  int k = tb.grid[static_cast<std::size_t>(cell)];
  const double* kt = tb.knots.data();
  if (tb.span <= 8) {
    for (int j = 1; j <= tb.span; ++j) k += t >= kt[k + j] ? 1 : 0;
  } else {
    k = static_cast<int>(std::upper_bound(kt + k + 1, kt + k + tb.span + 1, t) - kt) - 1;
  }
  if (!(kt[k] <= t && t < kt[k + 1])) k = find_segment(kt, n, t, -1);
  return k;
}

/// Scalar track: the value at t in [t_first, t_last) into *out from the table's records, the segment
/// into k; false (nothing written) on a Bezier segment.
template <typename Table>
inline bool scalar_inside(const Table& tb, int n, double t, double* out, int& k) {
  k = table_segment(tb, n, t);
  const double* r = tb.rec + static_cast<std::size_t>(k) * 8;
  if (!(r[2] <= t)) return false;
  const double s = std::clamp((t - r[0]) * r[1], 0.0, 1.0);
  *out = ((r[7] * s + r[6]) * s + r[5]) * s + r[4];
  return true;
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define ANIMKIT_TRACK_AVX2 1
bool cpu_has_avx2() {
  static const bool has = cpu_allows(CpuFeature::Avx2);
  return has;
}

/// Scalar track, contiguous output: evaluates times[i..] four at a time while all four lie in the
/// segment of record r (8 doubles: t_k, 1 / h_k, check interval, c0..c3); returns the index of the
/// first time it did not evaluate. Same operations in the same order as the per-time path
/// (multiplies and adds, no fused multiply-add), so the results are bit-identical. Stream: for
/// outputs much larger than the caches, non-temporal stores (after a scalar start up to a 32-byte
/// boundary), which save the read of each output line before it is written: a sorted batch runs at
/// the memory bandwidth, 16 instead of 24 bytes of traffic per time.
template <bool Stream>
__attribute__((target("avx2,prfchw"))) Eigen::Index scalar_run_avx2(const double* times,
                                                                    Eigen::Index i,
                                                                    Eigen::Index count, double* out,
                                                                    const double* r) {
  if (Stream) {
    for (; i < count && reinterpret_cast<std::uintptr_t>(out + i) % 32 != 0; ++i) {
      const double x = times[i];
      if (!(r[2] <= x && x < r[3])) return i;
      const double s = std::clamp((x - r[0]) * r[1], 0.0, 1.0);
      out[i] = ((r[7] * s + r[6]) * s + r[5]) * s + r[4];
    }
  }
  const __m256d t0 = _mm256_set1_pd(r[0]), ih = _mm256_set1_pd(r[1]);
  const __m256d lo = _mm256_set1_pd(r[2]), hi = _mm256_set1_pd(r[3]);
  const __m256d c0 = _mm256_set1_pd(r[4]), c1 = _mm256_set1_pd(r[5]);
  const __m256d c2 = _mm256_set1_pd(r[6]), c3 = _mm256_set1_pd(r[7]);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  for (; i + 4 <= count; i += 4) {
    _mm_prefetch(reinterpret_cast<const char*>(times + i + 256), _MM_HINT_T0);
    if (!Stream) __builtin_prefetch(out + i + 256, 1);
    const __m256d t = _mm256_loadu_pd(times + i);
    const __m256d in = _mm256_and_pd(_mm256_cmp_pd(lo, t, _CMP_LE_OQ), _mm256_cmp_pd(t, hi, _CMP_LT_OQ));
    if (_mm256_movemask_pd(in) != 0xF) break;
    const __m256d s = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(t, t0), ih), zero), one);
    __m256d v = _mm256_add_pd(_mm256_mul_pd(c3, s), c2);
    v = _mm256_add_pd(_mm256_mul_pd(v, s), c1);
    v = _mm256_add_pd(_mm256_mul_pd(v, s), c0);
    if (Stream) {
      _mm256_stream_pd(out + i, v);
    } else {
      _mm256_storeu_pd(out + i, v);
    }
  }
  return i;
}

/// Two fields f, f + 1 of the records r[0..3] (8 doubles each) as 4-lane vectors: lo = r[l][f],
/// hi = r[l][f + 1] (two 128-bit loads per vector and one unpack per field, no gathers).
__attribute__((target("avx2"))) inline void fields4(const double* const r[4], int f, __m256d& lo,
                                                    __m256d& hi) {
  const __m256d x = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r[0] + f)),
                                         _mm_loadu_pd(r[2] + f), 1);
  const __m256d y = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r[1] + f)),
                                         _mm_loadu_pd(r[3] + f), 1);
  lo = _mm256_unpacklo_pd(x, y);
  hi = _mm256_unpackhi_pd(x, y);
}

/// Scalar track, contiguous output, times in any order: four at a time, each time's segment from the
/// grid (cell index in vector registers, the `span` comparisons per lane), its record fields
/// transposed into vectors. Stops before a group with a time outside [t_first, t_last) or on a Bezier
/// segment (or a cell-edge rounding), and after a group whose times all share one segment (run gets
/// that segment, for scalar_run_avx2; else -1). Returns the index of the next time to evaluate.
/// Span is the template argument Span when it is > 0 (unrolled comparisons), else `span`.
template <int Span>
__attribute__((target("avx2,prfchw"))) Eigen::Index scalar_groups_avx2(
    const double* times, Eigen::Index i, Eigen::Index count, double* out, const int* grid,
    const double* knots, const double* rec, double t_first, double t_last, double scale, int cells,
    int span, int& run) {
  if (Span > 0) span = Span;
  const __m256d tf = _mm256_set1_pd(t_first), tl = _mm256_set1_pd(t_last);
  const __m256d sc = _mm256_set1_pd(scale), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m128i top = _mm_set1_epi32(cells - 1);
  run = -1;
  for (; i + 4 <= count; i += 4) {
    // This loop runs well below the memory bandwidth, where the hardware prefetchers fetch too
    // little ahead of the streamed times (a third slower than on cached times without this).
    _mm_prefetch(reinterpret_cast<const char*>(times + i + 256), _MM_HINT_T0);
    __builtin_prefetch(out + i + 256, 1);
    const __m256d t = _mm256_loadu_pd(times + i);
    const __m256d inside = _mm256_and_pd(_mm256_cmp_pd(t, tf, _CMP_GE_OQ), _mm256_cmp_pd(t, tl, _CMP_LT_OQ));
    if (_mm256_movemask_pd(inside) != 0xF) break;
    alignas(16) int cell[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(cell),
                    _mm_min_epi32(_mm256_cvttpd_epi32(_mm256_mul_pd(_mm256_sub_pd(t, tf), sc)), top));
    int k[4];
    for (int l = 0; l < 4; ++l) {
      const double x = times[i + l];
      int kl = grid[cell[l]];
      for (int j = 1; j <= span; ++j) kl += x >= knots[kl + j] ? 1 : 0;
      k[l] = kl;
    }
    const double* const r[4] = {rec + 8 * k[0], rec + 8 * k[1], rec + 8 * k[2], rec + 8 * k[3]};
    __m256d t0, ih, lo, hi, c0, c1, c2, c3;
    fields4(r, 0, t0, ih);
    fields4(r, 2, lo, hi);
    const __m256d ok = _mm256_and_pd(_mm256_cmp_pd(lo, t, _CMP_LE_OQ), _mm256_cmp_pd(t, hi, _CMP_LT_OQ));
    if (_mm256_movemask_pd(ok) != 0xF) break;
    fields4(r, 4, c0, c1);
    fields4(r, 6, c2, c3);
    const __m256d s = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(t, t0), ih), zero), one);
    __m256d v = _mm256_add_pd(_mm256_mul_pd(c3, s), c2);
    v = _mm256_add_pd(_mm256_mul_pd(v, s), c1);
    v = _mm256_add_pd(_mm256_mul_pd(v, s), c0);
    _mm256_storeu_pd(out + i, v);
    if (((k[0] ^ k[1]) | (k[0] ^ k[2]) | (k[0] ^ k[3])) == 0) {
      run = k[0];
      return i + 4;
    }
  }
  return i;
}
#endif

}  // namespace

void KeyframeTrack::build_batch_table(BatchTable& tb, Eigen::Index count) const {
  const int n = key_count();
  const int segments = n - 1;
  tb.t_first = times_.front();
  tb.t_last = times_.back();
  const double range = tb.t_last - tb.t_first;
  // Cells no wider than half the shortest segment (so a cell meets at most one key time), at most
  // 2^14 cells (64 KiB of indices) and not many more than the batch has times (building the grid
  // costs a binary search per cell); wider cells over clustered keys hold several segments.
  double min_h = range;
  for (int k = 0; k < segments; ++k) min_h = std::min(min_h, times_[k + 1] - times_[k]);
  const double want = std::ceil(2.0 * range / min_h);
  const double most = std::min(static_cast<double>(1 << 14),
                               std::max(2.0 * segments, static_cast<double>(count) / 2.0));
  tb.cells = static_cast<int>(std::clamp(want, 1.0, most));
  tb.scale = tb.cells / range;
  tb.grid.resize(static_cast<std::size_t>(tb.cells) + 1);
  for (int c = 0; c <= tb.cells; ++c) {
    tb.grid[c] = find_segment(times_.data(), n, std::min(tb.t_first + c / tb.scale, tb.t_last), -1);
  }
  tb.span = 0;
  for (int c = 0; c < tb.cells; ++c) tb.span = std::max(tb.span, tb.grid[c + 1] - tb.grid[c]);
  tb.span = std::max(tb.span, 1);
  tb.knots.assign(times_.begin(), times_.end());
  tb.knots.resize(static_cast<std::size_t>(n + tb.span + 1), std::numeric_limits<double>::infinity());
  tb.record = 4 + 4 * dim_;
  tb.records.assign(static_cast<std::size_t>(segments) * tb.record + 8, 0.0);
  const std::size_t misalign = reinterpret_cast<std::uintptr_t>(tb.records.data()) % 64;
  double* rec = tb.records.data() + (misalign ? (64 - misalign) / sizeof(double) : 0);
  tb.rec = rec;
  tb.bezier.assign(static_cast<std::size_t>(segments), 0);
  Segment seg;
  for (int k = 0; k < segments; ++k) {
    setup_segment(k, seg);
    double* r = rec + static_cast<std::size_t>(k) * tb.record;
    const bool bez = seg.mode == Interpolation::Bezier;
    tb.bezier[k] = bez ? 1 : 0;
    r[0] = seg.t0;
    r[1] = seg.inv_h;
    r[2] = bez ? std::numeric_limits<double>::infinity() : seg.t0;
    r[3] = seg.t1;
    if (!bez) {
      for (int d = 0; d < dim_; ++d) cubic_coefficients(seg, d, r + 4 + 4 * d);
    }
  }
}

void KeyframeTrack::evaluate_batch(const Eigen::Ref<const Eigen::VectorXd>& times,
                                   StridedMatrixRef out) const {
  require(out.rows() == times.size() && out.cols() == dim_, "KeyframeTrack::evaluate_batch: output is ",
          out.rows(), " by ", out.cols(), ", expected ", times.size(), " by ", dim_);
  const int n = key_count();
  require(n > 0, "KeyframeTrack::evaluate_batch: the track has no keys");
  const Eigen::Index count = times.size();
  const Eigen::Index row_stride = out.innerStride();
  const Eigen::Index stride = out.outerStride();
  double* data = out.data();
  const double* t = times.data();  // contiguous: Ref<const VectorXd> has unit inner stride
  if (n == 1 || count < 4 * static_cast<Eigen::Index>(n)) {
    // Small batches: the per-time path (its remembered segment serves sorted times).
    int hint = -1;
    for (Eigen::Index i = 0; i < count; ++i) evaluate_into(t[i], data + i * row_stride, stride, hint);
    return;
  }
  BatchTable table;
  build_batch_table(table, count);
  // 4 MiB of scalar output (more than a core's L2 cache) and contiguous: stream the stores.
  table.stream = dim_ == 1 && row_stride == 1 && count >= (Eigen::Index{1} << 19);
  const Eigen::Index chunk = 8192;
  const Eigen::Index chunks = (count + chunk - 1) / chunk;
#pragma omp parallel for schedule(static) if (chunks >= 8)
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index begin = c * chunk;
    const Eigen::Index end = std::min(count, begin + chunk);
    evaluate_chunk(table, t + begin, end - begin, data + begin * row_stride, row_stride, stride);
  }
}

void KeyframeTrack::evaluate_outside(const BatchTable& tb, double t, double* out,
                                     Eigen::Index stride) const {
  const int n = key_count();
  if (std::isnan(t)) {
    for (int d = 0; d < dim_; ++d) out[d * stride] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const KeyRegion region = locate_time(times_.data(), n, before_, after_, t);
  if (region != KeyRegion::Inside) {
    extrapolate(region == KeyRegion::After, t, out, stride);
    return;
  }
  // Wrapped by a cycle, or exactly the last key time.
  const int k = t < tb.t_last ? table_segment(tb, n, t) : n - 2;
  Segment seg;
  setup_segment(k, seg);
  evaluate_segment(seg, t, out, stride);
}

void KeyframeTrack::evaluate_chunk(const BatchTable& tb, const double* times, Eigen::Index count,
                                   double* out, Eigen::Index row_stride, Eigen::Index stride) const {
  const int n = key_count();
  const int rec_size = tb.record;
  Segment seg;
  // Times from i on, one at a time (general dimension and strides, and the groups the vector path
  // leaves).
  auto one = [&](Eigen::Index i) {
    const double t = times[i];
    double* o = out + i * row_stride;
    if (!(t >= tb.t_first && t < tb.t_last)) {
      evaluate_outside(tb, t, o, stride);
      return;
    }
    const int k = table_segment(tb, n, t);
    if (tb.bezier[k]) {
      setup_segment(k, seg);
      evaluate_segment(seg, t, o, stride);
      return;
    }
    const double* r = tb.rec + static_cast<std::size_t>(k) * rec_size;
    const double s = std::clamp((t - r[0]) * r[1], 0.0, 1.0);
    for (int d = 0; d < dim_; ++d) {
      const double* c = r + 4 + 4 * d;
      o[d * stride] = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    }
  };
  Eigen::Index i = 0;
  if (dim_ == 1 && row_stride == 1) {
    // Scalar track, contiguous output: groups of 4 times; after a group whose times all fell in one
    // segment (sorted times), the next groups try that segment four at a time.
#ifdef ANIMKIT_TRACK_AVX2
    const bool vector = cpu_has_avx2();
#else
    const bool vector = false;
#endif
    int run = -1;
    while (i < count) {
#ifdef ANIMKIT_TRACK_AVX2
      if (vector) {
        // Sorted stretches four at a time in one segment, other stretches through the grid; the
        // loop below takes the group neither handles.
        Eigen::Index before = -1;
        while (i != before) {
          before = i;
          if (run >= 0) {
            const double* r = tb.rec + static_cast<std::size_t>(run) * 8;
            i = tb.stream ? scalar_run_avx2<true>(times, i, count, out, r)
                          : scalar_run_avx2<false>(times, i, count, out, r);
          }
          if (tb.span <= 8) {
            auto* groups = tb.span == 1   ? &scalar_groups_avx2<1>
                           : tb.span == 2 ? &scalar_groups_avx2<2>
                                          : &scalar_groups_avx2<0>;
            i = groups(times, i, count, out, tb.grid.data(), tb.knots.data(), tb.rec, tb.t_first,
                       tb.t_last, tb.scale, tb.cells, tb.span, run);
          }
        }
      }
#endif
      const Eigen::Index begin = i;
      const Eigen::Index stop = std::min(count, i + 4);
      int first = -1, differ = 0;  // branch-free: random times make k == first a coin toss
      for (; i < stop; ++i) {
        const double t = times[i];
        int k = -1;
        if (!(t >= tb.t_first && t < tb.t_last && scalar_inside(tb, n, t, out + i, k))) {
          one(i);
          k = -1;
        }
        first = i == begin ? k : first;
        differ |= k ^ first;
      }
      run = vector && differ == 0 ? first : -1;
    }
#ifdef ANIMKIT_TRACK_AVX2
    if (tb.stream) _mm_sfence();  // the non-temporal stores are visible before the batch returns
#endif
    return;
  }
  for (; i < count; ++i) one(i);
}

inline void KeyframeTrack::evaluate_into(double t, double* out, Eigen::Index stride,
                                         int& hint) const {
  const int n = key_count();
  require(n > 0, "KeyframeTrack::evaluate: the track has no keys");
  if (std::isnan(t)) {
    for (int d = 0; d < dim_; ++d) out[d * stride] = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (n == 1) {
    for (int d = 0; d < dim_; ++d) out[d * stride] = values_[d];
    return;
  }
  const KeyRegion region = locate_time(times_.data(), n, before_, after_, t);
  if (region == KeyRegion::Inside) {
    hint = find_segment(times_.data(), n, t, hint);
    Segment seg;
    setup_segment(hint, seg);
    evaluate_segment(seg, t, out, stride);
  } else {
    extrapolate(region == KeyRegion::After, t, out, stride);
  }
}

inline void KeyframeTrack::evaluate_segment(const Segment& seg, double t, double* out,
                                     Eigen::Index stride) const {
  const int k = seg.k;
  const double* p0 = value_ptr(k);
  const double* p1 = value_ptr(k + 1);
  if (t >= seg.t1) {
    // Exactly the next key's value (the cubic's coefficients sum to it only up to rounding).
    for (int d = 0; d < dim_; ++d) out[d * stride] = p1[d];
    return;
  }
  // The same s as evaluate_chunk's sweeps, so single and batch evaluations agree to the bit.
  const double s = std::clamp((t - seg.t0) * seg.inv_h, 0.0, 1.0);
  if (seg.mode != Interpolation::Bezier) {
    for (int d = 0; d < dim_; ++d) {
      double c[4];
      cubic_coefficients(seg, d, c);
      out[d * stride] = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    }
    return;
  }
  // Bezier: control points in time t0, t0 + f len0, t1 - f len1, t1 (flat handles at h/3 when unset).
  const double h = seg.h;
  const double len0 = has_handles_[k] ? right_handle_time_[k] - seg.t0 : h / 3.0;
  const double len1 = has_handles_[k + 1] ? seg.t1 - left_handle_time_[k + 1] : h / 3.0;
  const double f = fit_bezier_handles(seg.t0, len0, len1, seg.t1);
  const double u = bezier_parameter_at(seg.t0, seg.t0 + f * len0, seg.t1 - f * len1, seg.t1, t);
  const double* r0 = right_handle_value_.data() + static_cast<std::size_t>(k) * dim_;
  const double* l1 = left_handle_value_.data() + static_cast<std::size_t>(k + 1) * dim_;
  for (int d = 0; d < dim_; ++d) {
    const double v1 = has_handles_[k] ? p0[d] + f * (r0[d] - p0[d]) : p0[d];
    const double v2 = has_handles_[k + 1] ? p1[d] + f * (l1[d] - p1[d]) : p1[d];
    out[d * stride] = u <= 0.0 ? p0[d] : (u >= 1.0 ? p1[d] : cubic_bezier(p0[d], v1, v2, p1[d], u));
  }
}

void KeyframeTrack::extrapolate(bool after, double t, double* out, Eigen::Index stride) const {
  const int n = key_count();
  const int key = after ? n - 1 : 0;
  const double* p = value_ptr(key);
  const Extrapolation mode = after ? after_ : before_;
  if (mode != Extrapolation::Linear) {
    for (int d = 0; d < dim_; ++d) out[d * stride] = p[d];
    return;
  }
  // Slope of the end segment at the end key.
  const int seg = after ? n - 2 : 0;
  const double dt = t - times_[key];
  const double h = times_[seg + 1] - times_[seg];
  const double* pa = value_ptr(seg);
  const double* pb = value_ptr(seg + 1);
  switch (modes_[seg]) {
    case Interpolation::Constant:
      for (int d = 0; d < dim_; ++d) out[d * stride] = p[d];
      return;
    case Interpolation::Linear:
      for (int d = 0; d < dim_; ++d) out[d * stride] = p[d] + dt * (pb[d] - pa[d]) / h;
      return;
    case Interpolation::Hermite: {
      const double* m = (after ? in_tangent_.data() : out_tangent_.data()) +
                        static_cast<std::size_t>(key) * dim_;
      for (int d = 0; d < dim_; ++d) out[d * stride] = p[d] + dt * m[d];
      return;
    }
    case Interpolation::CatmullRom:
    case Interpolation::KochanekBartels: {
      const TangentSide side = after ? TangentSide::Incoming : TangentSide::Outgoing;
      const TangentStencil st = modes_[seg] == Interpolation::CatmullRom
                                    ? catmull_rom_tangent(times_.data(), n, key, false)
                                    : kochanek_bartels_tangent(times_.data(), n, key, tcb_[key],
                                                               side, false);
      for (int d = 0; d < dim_; ++d) {
        out[d * stride] = p[d] + dt * apply_stencil(st, values_.data(), dim_, d);
      }
      return;
    }
    case Interpolation::Bezier: {
      const double ht = after ? times_[key] - left_handle_time_[key]
                              : right_handle_time_[key] - times_[key];
      const double* hv = (after ? left_handle_value_.data() : right_handle_value_.data()) +
                         static_cast<std::size_t>(key) * dim_;
      const bool sloped = has_handles_[key] && ht > 0.0;
      for (int d = 0; d < dim_; ++d) {
        const double slope = sloped ? (after ? p[d] - hv[d] : hv[d] - p[d]) / ht : 0.0;
        out[d * stride] = p[d] + dt * slope;
      }
      return;
    }
  }
}

}  // namespace animkit
