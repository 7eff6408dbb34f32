#include "blendshape/blend_shapes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"

namespace animkit {

namespace {

using Eigen::Index;
constexpr Index B = BlendShapes::kBlockValues;

/// One evaluation: out[n] = base[n] + sum_t w[t] * D_t[n] over the blocked deltas `deltas`
/// (block b, target t at ((b * T) + t) * B), in parallel over blocks. Zero weights are skipped.
template <typename Delta, typename Out>
void blend_blocks(const double* base, const Delta* deltas, const double* w, Index size, Index num_targets,
                  Index num_blocks, Out* out) {
#pragma omp parallel for schedule(dynamic, 8) if (num_blocks > 1)
  for (Index b = 0; b < num_blocks; ++b) {
    alignas(64) double acc[B];
    const Index begin = b * B;
    const Index len = std::min(B, size - begin);
    const double* f0 = base + begin;
    for (Index j = 0; j < len; ++j) acc[j] = f0[j];
    for (Index j = len; j < B; ++j) acc[j] = 0.0;
    const Delta* d = deltas + b * num_targets * B;
    Index t = 0;
    // Two targets per sweep halve the loads and stores of the accumulator block.
    while (t < num_targets) {
      while (t < num_targets && w[t] == 0.0) { ++t; d += B; }
      if (t == num_targets) break;
      const double wa = w[t];
      const Delta* da = d;
      ++t; d += B;
      while (t < num_targets && w[t] == 0.0) { ++t; d += B; }
      if (t == num_targets) {
        for (Index j = 0; j < B; ++j) acc[j] += wa * static_cast<double>(da[j]);
        break;
      }
      const double wb = w[t];
      const Delta* db = d;
      ++t; d += B;
      for (Index j = 0; j < B; ++j)
        acc[j] += wa * static_cast<double>(da[j]) + wb * static_cast<double>(db[j]);
    }
    Out* o = out + begin;
    for (Index j = 0; j < len; ++j) o[j] = static_cast<Out>(acc[j]);
  }
}

}  // namespace

BlendShapes::BlendShapes(Eigen::Ref<const Eigen::VectorXd> base, Index components, Index num_targets,
                         DeltaPrecision precision)
    : BlendShapes(base, components, num_targets, precision, false) {}

BlendShapes::BlendShapes(Eigen::Ref<const Eigen::VectorXd> base, Index components, Index num_targets,
                         DeltaPrecision precision, bool column_major)
    : base_(base), components_(components), size_(base.size()), num_targets_(num_targets),
      column_major_(column_major), precision_(precision) {
  require(num_targets >= 1, "blend shapes: no targets (a blend needs at least one target)");
  require(components >= 1, "blend shapes: components = ", components, " must be >= 1");
  require(size_ % components == 0, "blend shapes: the base has ", size_, " values, not a multiple of ",
          components, " components");
  for (Index n = 0; n < size_; ++n) {
    if (!std::isfinite(base_[n])) {
      const Index points = size_ / components;
      fail("blend shapes: the base value at point ", column_major ? n % points : n / components,
           " component ", column_major ? n / points : n % components, " is ", base_[n], " (not finite)");
    }
  }
  num_blocks_ = (size_ + B - 1) / B;
  const std::size_t storage = static_cast<std::size_t>(num_blocks_ * num_targets_ * B);
  if (precision_ == DeltaPrecision::Float)
    deltas_f_.assign(storage, 0.0f);
  else
    deltas_d_.assign(storage, 0.0);
  names_.resize(static_cast<std::size_t>(num_targets_));
  for (Index t = 0; t < num_targets_; ++t) names_[static_cast<std::size_t>(t)] = "Target" + std::to_string(t);
  is_set_.assign(static_cast<std::size_t>(num_targets_), 0);
}

BlendShapes::BlendShapes(Eigen::Ref<const Eigen::VectorXf> base, Index components, Index num_targets,
                         DeltaPrecision precision)
    : BlendShapes(Eigen::VectorXd(base.cast<double>()), components, num_targets, precision) {}

BlendShapes::BlendShapes(const Eigen::MatrixXd& base, const std::vector<Eigen::MatrixXd>& targets,
                         const std::vector<std::string>& names, DeltaPrecision precision)
    : BlendShapes(Eigen::Map<const Eigen::VectorXd>(base.data(), base.size()), std::max<Index>(base.cols(), 1),
                  static_cast<Index>(targets.size()), precision, true) {
  require(names.empty() || names.size() == targets.size(), "blend shapes: ", names.size(),
          " names given for ", targets.size(), " targets");
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const Index ti = static_cast<Index>(t);
    const std::string name = names.empty() ? std::string() : names[t];
    if (!name.empty()) names_[t] = name;
    require(targets[t].rows() == base.rows(), "blend shapes: point count mismatch: target ", describe(ti),
            " has ", targets[t].rows(), " points, the base has ", base.rows());
    require(targets[t].cols() == base.cols(), "blend shapes: target ", describe(ti), " has ",
            targets[t].cols(), " components per point, the base has ", base.cols());
    store_target(ti, targets[t].data(), targets[t].size(), name);
  }
}

std::string BlendShapes::describe(Index index) const {
  std::ostringstream os;
  os << index << " (\"" << names_[static_cast<std::size_t>(index)] << "\")";
  return os.str();
}

template <typename Scalar>
void BlendShapes::store_target(Index index, const Scalar* target, Index count, const std::string& name) {
  require(index >= 0 && index < num_targets_, "blend shapes: target index ", index, " is out of range [0, ",
          num_targets_, ")");
  if (!name.empty()) names_[static_cast<std::size_t>(index)] = name;
  const Index points = num_points();
  if (count != size_) {
    if (count % components_ == 0) {
      fail("blend shapes: point count mismatch: target ", describe(index), " has ", count / components_,
           " points, the base has ", points);
    }
    fail("blend shapes: point count mismatch: target ", describe(index), " has ", count,
         " values (not a multiple of ", components_, " components), the base has ", points, " points (",
         size_, " values)");
  }
  for (Index n = 0; n < size_; ++n) {
    const double delta = static_cast<double>(target[n]) - base_[n];
    if (!std::isfinite(delta)) {
      const Index point = column_major_ ? n % points : n / components_;
      const Index component = column_major_ ? n / points : n % components_;
      fail("blend shapes: target ", describe(index), " has a non-finite value at point ", point,
           " component ", component, ": ", static_cast<double>(target[n]), " (delta ", delta, ")");
    }
    const Index at = chunk_offset(n / B, index) + n % B;
    if (precision_ == DeltaPrecision::Float)
      deltas_f_[static_cast<std::size_t>(at)] = static_cast<float>(delta);
    else
      deltas_d_[static_cast<std::size_t>(at)] = delta;
  }
  is_set_[static_cast<std::size_t>(index)] = 1;
}

void BlendShapes::set_target(Index index, Eigen::Ref<const Eigen::VectorXd> target, const std::string& name) {
  store_target(index, target.data(), target.size(), name);
}

void BlendShapes::set_target(Index index, Eigen::Ref<const Eigen::VectorXf> target, const std::string& name) {
  store_target(index, target.data(), target.size(), name);
}

void BlendShapes::require_ready() const {
  for (Index t = 0; t < num_targets_; ++t) {
    require(is_set_[static_cast<std::size_t>(t)] != 0, "blend shapes: target ", t, " was never set");
  }
}

Index BlendShapes::check_weights(const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  require(weights.size() == num_targets_, "blend shapes: ", weights.size(), " weights given for ",
          num_targets_, " targets");
  Index nonzero = 0;
  for (Index t = 0; t < num_targets_; ++t) {
    // (The message is built only on failure: describe() makes a string.)
    if (!std::isfinite(weights[t])) fail("blend shapes: non-finite weight for target ", describe(t), ": ", weights[t]);
    if (weights[t] != 0.0) ++nonzero;
  }
  return nonzero;
}

template <typename Out>
void BlendShapes::blend(const Eigen::Ref<const Eigen::VectorXd>& weights, Out* out) const {
  require_ready();
  check_weights(weights);
  if (precision_ == DeltaPrecision::Float) {
    blend_blocks(base_.data(), deltas_f_.data(), weights.data(), size_, num_targets_, num_blocks_, out);
  } else {
    blend_blocks(base_.data(), deltas_d_.data(), weights.data(), size_, num_targets_, num_blocks_, out);
  }
}

void BlendShapes::evaluate(const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Ref<Eigen::VectorXd> out) const {
  require(out.size() == size_, "blend shapes: output has ", out.size(), " values, expected ", size_);
  blend(weights, out.data());
}

void BlendShapes::evaluate(const Eigen::Ref<const Eigen::VectorXd>& weights, Eigen::Ref<Eigen::VectorXf> out) const {
  require(out.size() == size_, "blend shapes: output has ", out.size(), " values, expected ", size_);
  blend(weights, out.data());
}

Eigen::MatrixXd BlendShapes::evaluate(const Eigen::Ref<const Eigen::VectorXd>& weights) const {
  const Index points = num_points();
  if (column_major_) {
    Eigen::MatrixXd result(points, components_);
    blend(weights, result.data());
    return result;
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(points, components_);
  blend(weights, rows.data());
  return rows;
}

Index BlendShapes::target_index(const std::string& name) const {
  for (std::size_t t = 0; t < names_.size(); ++t) {
    if (names_[t] == name) return static_cast<Index>(t);
  }
  std::ostringstream known;
  for (std::size_t t = 0; t < names_.size(); ++t) known << (t ? ", " : "") << '"' << names_[t] << '"';
  fail("blend shapes: no target named \"", name, "\" (targets: ", known.str(), ")");
}

const std::string& BlendShapes::target_name(Index index) const {
  require(index >= 0 && index < num_targets_, "blend shapes: target index ", index, " is out of range [0, ",
          num_targets_, ")");
  return names_[static_cast<std::size_t>(index)];
}

Eigen::VectorXd BlendShapes::delta(Index index) const {
  require(index >= 0 && index < num_targets_, "blend shapes: target index ", index, " is out of range [0, ",
          num_targets_, ")");
  Eigen::VectorXd d(size_);
  for (Index n = 0; n < size_; ++n) {
    const std::size_t at = static_cast<std::size_t>(chunk_offset(n / B, index) + n % B);
    d[n] = precision_ == DeltaPrecision::Float ? static_cast<double>(deltas_f_[at]) : deltas_d_[at];
  }
  return d;
}

}  // namespace animkit
