// Integrator names, the factory and pin handling (see cloth/integrator.h).
#include "cloth/integrator.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "cloth/explicit_integrators.h"
#include "cloth/implicit_euler.h"
#include "cloth/local_global.h"
#include "common/error.h"

namespace animkit::cloth {

const char* to_string(IntegratorType type) {
  switch (type) {
    case IntegratorType::ExplicitEuler: return "ExplicitEuler";
    case IntegratorType::SymplecticEuler: return "SymplecticEuler";
    case IntegratorType::RK4: return "RK4";
    case IntegratorType::ImplicitEuler: return "ImplicitEuler";
    case IntegratorType::LocalGlobal: return "LocalGlobal";
  }
  return "unknown";
}

IntegratorType integrator_from_string(const std::string& name) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  };
  const std::string key = lower(name);
  for (IntegratorType type :
       {IntegratorType::ExplicitEuler, IntegratorType::SymplecticEuler, IntegratorType::RK4,
        IntegratorType::ImplicitEuler, IntegratorType::LocalGlobal}) {
    if (key == lower(to_string(type))) return type;
  }
  fail("unknown integrator \"", name,
       "\" (expected ExplicitEuler, SymplecticEuler, RK4, ImplicitEuler or LocalGlobal)");
}

std::unique_ptr<Integrator> make_integrator(IntegratorType type, const IntegratorOptions& options) {
  switch (type) {
    case IntegratorType::ExplicitEuler: return std::make_unique<ExplicitEuler>();
    case IntegratorType::SymplecticEuler: return std::make_unique<SymplecticEuler>();
    case IntegratorType::RK4: return std::make_unique<RK4>();
    case IntegratorType::ImplicitEuler: return make_implicit_euler(options);
    case IntegratorType::LocalGlobal: return make_local_global(options);
  }
  fail("make_integrator: unknown integrator type ", static_cast<int>(type));
}

void apply_pins(const System& system, double t, State& state) {
  // The velocity of a driven pin is the central difference (p(t + d) - p(t - d)) / (2 d) with
  // d = cbrt(eps) max(1, |t|): truncation O(d^2) and round-off O(eps / d) balance near 1e-11
  // relative to the path's scale.
  const Model& model = system.model();
  const double d = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(t));
  for (std::size_t k = 0; k < model.pinned.size(); ++k) {
    const int p = model.pinned[k];
    state.x.row(p) = model.pin_position(k, t).transpose();
    if (!model.pin_paths.empty() && model.pin_paths[k]) {
      const Vec3 ahead = model.pin_paths[k](t + d), behind = model.pin_paths[k](t - d);
      state.v.row(p) = ((ahead - behind) / (2.0 * d)).transpose();
    } else {
      state.v.row(p).setZero();
    }
  }
}

Vec3 pin_acceleration(const Model& model, std::size_t k, double t) {
  if (model.pin_paths.empty() || !model.pin_paths[k]) return Vec3::Zero();
  const double d = std::sqrt(std::sqrt(std::numeric_limits<double>::epsilon())) * std::max(1.0, std::abs(t));
  const PinPath& path = model.pin_paths[k];
  return (path(t + d) - 2.0 * path(t) + path(t - d)) / (d * d);
}

}  // namespace animkit::cloth
