// Scenes and measurements shared by the cloth solver tests: the state a model starts from, its
// mechanical energy, the least-squares convergence order of an error series, a one-spring
// oscillator, and two randomly perturbed lecture grids (hand_grid.h). Header-only.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "cloth/forces.h"
#include "cloth/integrator.h"
#include "cloth/model.h"
#include "hand_grid.h"

namespace animkit::test {

/// The model's initial state at t = 0: x = x0, v = v0 (#V by 3 each).
inline cloth::State initial_state(const cloth::Model& m) {
  cloth::State s;
  s.x = m.x0;
  s.v = m.v0;
  return s;
}

/// Least-squares slope of log(e) against log(h) (h, e of equal length >= 2): the measured order
/// of an error series e(h) ~ C h^p.
inline double loglog_slope(const std::vector<double>& h, const std::vector<double>& e) {
  const double n = static_cast<double>(h.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Mechanical energy of a state: kinetic sum_i m_i |v_i|^2 / 2 plus the system's potentials
/// (springs and gravity, System::potentials).
inline double mechanical_energy(const cloth::System& system, const cloth::State& s) {
  double kinetic = 0.0;
  for (Eigen::Index i = 0; i < s.v.rows(); ++i) kinetic += 0.5 * system.mass()[i] * s.v.row(i).squaredNorm();
  return kinetic + system.potentials(s.x).total();
}

/// One spring along x (rest length 1 m, ks 100 N/m, undamped) between vertex 0, pinned at the
/// origin, and vertex 1 (1 kg) at x = 1.5 m moving at 2 m/s along x: a linear oscillator of
/// omega = sqrt(ks / m) = 10 rad/s that stays on the x axis.
inline cloth::Model pinned_spring_oscillator() {
  cloth::Model m;
  m.x0.resize(2, 3);
  m.x0 << 0, 0, 0, 1.5, 0, 0;
  m.v0 = Points::Zero(2, 3);
  m.v0(1, 0) = 2.0;
  m.mass.resize(2);
  m.mass << 1.0, 1.0;
  m.springs.add(0, 1, 1.0, 100.0, 0.0, cloth::SpringType::Structural);
  m.pinned = {0};
  return m;
}

/// Energy of pinned_spring_oscillator() in state s: 1/2 m |v_1|^2 + 1/2 ks u^2, with the spring's
/// extension u = |x_1 - x_0| - 1.
inline double pinned_spring_energy(const cloth::State& s) {
  const double u = (s.x.row(1) - s.x.row(0)).norm() - 1.0;
  return 0.5 * s.v.row(1).squaredNorm() + 0.5 * 100.0 * u * u;
}

/// A 5 x 5 hand grid (spacing 0.1 m, top corners pinned, spring damping kd on every spring) whose
/// vertices are moved by amplitude * spacing * U(-1, 1) per coordinate and given velocities
/// 0.5 * U(-1, 1) per coordinate (drawn in that order, vertex by vertex, from mt19937(seed));
/// pinned vertices at rest.
inline cloth::Model perturbed_grid_5x5(double kd, unsigned seed, double amplitude) {
  HandGrid g;
  g.nx = 5;
  g.ny = 5;
  g.kd = kd;
  cloth::Model m = hand_grid(g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
    for (int d = 0; d < 3; ++d) {
      m.x0(i, d) += amplitude * g.spacing * U(rng);
      m.v0(i, d) = 0.5 * U(rng);
    }
  }
  for (int p : m.pinned) m.v0.row(p).setZero();
  return m;
}

/// The hand grid `g` with every vertex moved by amplitude * (U, U, U) (m) and given the velocity
/// (U, U, U) (m/s), U uniform in [-1, 1) drawn from mt19937(seed); pinned vertices included.
inline cloth::Model jittered_grid(const HandGrid& g, unsigned seed, double amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  cloth::Model m = hand_grid(g);
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
    m.x0.row(i) += amplitude * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    m.v0.row(i) << u(rng), u(rng), u(rng);
  }
  return m;
}

}  // namespace animkit::test
