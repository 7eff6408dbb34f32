// The energy ledger closes with obstacles and driven pins: the contact work (energy the collision
// pass's position projection puts into the springs and the gravity potential) and the pin work
// (the trapezoid integral of the driven pins' power f_pin . v_pin) keep the ledger total constant
// to the integrator's error. References: a closed-form driven oscillator, and the same runs with
// the contact work left out of the total.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "cloth/simulator.h"
#include "cloth_test_scenes.h"
#include "hand_grid.h"

namespace animkit::cloth {
namespace {

constexpr double kG = 9.81;

// A bob of mass m hanging from a spring (stiffness k, rest length L, undamped) whose top vertex
// (mass m_top) is pinned and driven along z: z_top(t) = A sin(w t). Gravity -g z. The bob starts
// at rest at its static equilibrium z = -L - m g / k while the top moves at A w. With
// u = z - z_top + L + m g / k, u'' = -w0^2 u + A w^2 sin(w t) (w0^2 = k / m), u(0) = 0,
// u'(0) = -A w:
//   u(t) = D sin(w0 t) + B sin(w t),  B = A w^2 / (w0^2 - w^2),  D = -A w w0 / (w0^2 - w^2).
// The force the pin exerts on the top vertex is f_pin = m_top a_top - f_top, f_top = -k s -
// m_top g with the spring's extension s = z_top - z - L = m g / k - u, so its work is
//   W(t) = 1/2 m_top (v_top(t)^2 - v_top(0)^2) + (m_top + m) g (z_top(t) - z_top(0))
//          - k int_0^t u v_top dt,
//   int_0^t u v_top = D A w / 2 [(1 - cos((w0 + w) t)) / (w0 + w) + (1 - cos((w0 - w) t)) /
//                     (w0 - w)] + B A (1 - cos(2 w t)) / 4.
struct DrivenBob {
  double m_top = 0.05, m = 0.1, k = 40.0, L = 0.5, A = 0.05, w = 7.0;
  double w0() const { return std::sqrt(k / m); }
  double B() const { return A * w * w / (w0() * w0() - w * w); }
  double D() const { return -A * w * w0() / (w0() * w0() - w * w); }
  double z_top(double t) const { return A * std::sin(w * t); }
  double v_top(double t) const { return A * w * std::cos(w * t); }
  double u(double t) const { return D() * std::sin(w0() * t) + B() * std::sin(w * t); }
  double z(double t) const { return u(t) + z_top(t) - L - m * kG / k; }
  double pin_work(double t) const {
    const double a = w0() + w, b = w0() - w;
    const double uv = 0.5 * D() * A * w * ((1.0 - std::cos(a * t)) / a + (1.0 - std::cos(b * t)) / b) +
                      0.25 * B() * A * (1.0 - std::cos(2.0 * w * t));
    return 0.5 * m_top * (v_top(t) * v_top(t) - v_top(0.0) * v_top(0.0)) +
           (m_top + m) * kG * (z_top(t) - z_top(0.0)) - k * uv;
  }
  Model model() const {
    Model mo;
    mo.x0.resize(2, 3);
    mo.x0 << 0, 0, 0, 0, 0, -L - m * kG / k;
    mo.v0 = Points::Zero(2, 3);
    mo.mass.resize(2);
    mo.mass << m_top, m;
    mo.springs.add(0, 1, L, k, 0.0, SpringType::Structural);
    mo.pinned = {0};
    const double amp = A, freq = w;
    mo.pin_paths = {[amp, freq](double t) { return Vec3(0.0, 0.0, amp * std::sin(freq * t)); }};
    return mo;
  }
};

struct PinRun {
  double work_error = 0.0;   // max over steps of |pin_work - W(t)|
  double total_drift = 0.0;  // max over steps of |total - total_0|
  double bob_error = 0.0;    // max over steps of |z - z(t)| of the bob
  double work_scale = 0.0;   // max over steps of |W(t)|
};

PinRun run_driven_bob(IntegratorType type, double h, double T) {
  const DrivenBob bob;
  Simulator sim(bob.model(), ForceField{Vec3(0.0, 0.0, -kG)}, type, h);
  PinRun r;
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    EXPECT_TRUE(sim.step()) << sim.status().message();
    const EnergyRecord& e = sim.energy();
    const double t = e.time;
    r.work_error = std::max(r.work_error, std::abs(e.pin_work - bob.pin_work(t)));
    r.work_scale = std::max(r.work_scale, std::abs(bob.pin_work(t)));
    r.total_drift = std::max(r.total_drift, std::abs(e.total - sim.initial_total()));
    r.bob_error = std::max(r.bob_error, std::abs(sim.state().x(1, 2) - bob.z(t)));
    EXPECT_EQ(e.contact_work, 0.0);
  }
  return r;
}

TEST(ClothEnergyClosure, DrivenPinWorkMatchesTheClosedForm) {
  // Over 2 s (14 periods of the bob, 2 of the drive): the simulated bob follows the closed form
  // (so the reference motion is the simulated one), pin_work follows W(t), and the ledger total
  // stays constant to the integrator's error. The pin work is a trapezoid sum of the pin power,
  // so its error falls like h^2 for both integrators; the total's drift falls like h for
  // symplectic Euler (its energy error) and like h^2 for RK4 (the quadrature's error; RK4's own,
  // h^4, is far below it: the bob's position error falls from 1.6e-8 to 4e-12 m).
  const double T = 2.0;
  const std::vector<double> steps{2e-3, 1e-3, 5e-4, 2.5e-4};
  for (const IntegratorType type : {IntegratorType::RK4, IntegratorType::SymplecticEuler}) {
    const bool rk4 = type == IntegratorType::RK4;
    std::vector<double> work, drift;
    for (const double h : steps) {
      const PinRun r = run_driven_bob(type, h, T);
      const double q = h / 1e-3;
      EXPECT_GT(r.work_scale, 0.05);  // the pin does work of the order of the bob's energy
      // Measured at h = 1e-3: work error 9.8e-7 (RK4), 9.7e-6 (symplectic Euler); total drift
      // 9.8e-7 (RK4), 2.2e-4 (symplectic Euler); bob error 1.0e-9 m (RK4), 1.3e-5 m.
      EXPECT_LT(r.work_error, (rk4 ? 2e-6 : 2e-5) * q * q) << to_string(type) << " h " << h;
      EXPECT_LT(r.total_drift, rk4 ? 2e-6 * q * q : 4e-4 * q) << to_string(type) << " h " << h;
      EXPECT_LT(r.bob_error, rk4 ? 2e-9 * q * q * q * q : 2.5e-5 * q * q) << to_string(type) << " h " << h;
      work.push_back(r.work_error);
      drift.push_back(r.total_drift);
    }
    const double work_order = test::loglog_slope(steps, work);
    const double drift_order = test::loglog_slope(steps, drift);
    EXPECT_NEAR(work_order, 2.0, 0.1) << to_string(type);
    EXPECT_NEAR(drift_order, rk4 ? 2.0 : 1.0, 0.1) << to_string(type);
  }
}

TEST(ClothEnergyClosure, FixedPinsAndNoObstaclesLeaveTheLedgerAsItWas) {
  // Fixed pins (pin_paths empty, or present with empty functions) do no work: pin_work is exactly
  // 0, as is contact_work without obstacles and with an obstacle nothing touches, and the total
  // is bitwise the former kinetic + springs + gravity + dissipated - wind_work.
  test::HandGrid g;
  g.kd = 0.1;
  ForceField field;
  field.wind = Vec3(0.5, 0.0, 2.0);
  field.drag_coefficient = 1.0;
  field.air_damping = 0.1;
  Model with_paths = test::hand_grid(g);
  with_paths.pin_paths.resize(with_paths.pinned.size());  // all fixed
  for (const int variant : {0, 1, 2}) {
    Simulator sim(variant == 1 ? with_paths : test::hand_grid(g), field, IntegratorType::RK4, 1e-3);
    if (variant == 2) sim.collisions().add(make_plane(Vec3(0.0, 0.0, -10.0), Vec3(0.0, 0.0, 1.0)));
    for (int k = 0; k < 300; ++k) {
      ASSERT_TRUE(sim.step()) << sim.status().message();
      const EnergyRecord& e = sim.energy();
      ASSERT_EQ(e.pin_work, 0.0) << "variant " << variant << " step " << k;
      ASSERT_EQ(e.contact_work, 0.0) << "variant " << variant << " step " << k;
      ASSERT_EQ(e.total, e.kinetic + e.spring[0] + e.spring[1] + e.spring[2] + e.gravity + e.dissipated -
                             e.wind_work);
    }
    EXPECT_NE(sim.energy().wind_work, 0.0);
  }
}

// Cloth (6 x 6 hand grid, 0.5 m square, 1 kg, undamped, no pins) dropped onto a sphere (radius
// 0.2 m, 0.1 m below it) or onto the ground (tilted by 0.3 rad about x, its lowest edge 0.1 m up,
// sliding at 0.5 m/s along x), thickness 5 mm, for 0.5 s.
struct ContactRun {
  double booked = 0.0;    // max |total - total before the first contact| from the first contact on
  double unbooked = 0.0;  // the same with contact_work left out of the total
  double contact_work = 0.0;
  double dissipated = 0.0;
  int first_contact = -1;
};

std::unique_ptr<Simulator> drop_scene(bool sphere, double friction, IntegratorType type, double h) {
  test::HandGrid g;
  g.pin_top_corners = false;
  g.z = sphere ? 0.3 : 0.1;
  Model model = test::hand_grid(g);
  if (!sphere) {
    const double angle = 0.3;
    for (Eigen::Index i = 0; i < model.x0.rows(); ++i) {
      const double y = model.x0(i, 1);
      model.x0(i, 1) = y * std::cos(angle);
      model.x0(i, 2) = g.z + y * std::sin(angle);
      model.v0(i, 0) = 0.5;
    }
  }
  auto sim = std::make_unique<Simulator>(model, ForceField{}, type, h);
  sim->collisions().thickness = 0.005;
  sim->collisions().friction = friction;
  if (sphere) {
    sim->collisions().add(make_sphere(Vec3(0.25, 0.25, 0.0), 0.2));
  } else {
    sim->collisions().add(make_plane(Vec3::Zero(), Vec3(0.0, 0.0, 1.0)));
  }
  return sim;
}

ContactRun drop(bool sphere, double friction, IntegratorType type, double h) {
  const auto sim = drop_scene(sphere, friction, type, h);
  ContactRun r;
  double before = sim->energy().total;
  const long n = std::lround(0.5 / h);
  for (long k = 0; k < n; ++k) {
    EXPECT_TRUE(sim->step()) << sim->status().message();
    const EnergyRecord& e = sim->energy();
    if (r.first_contact < 0) {
      if (e.contact_work == 0.0) {
        before = e.total;
        continue;
      }
      r.first_contact = static_cast<int>(k);
    }
    r.booked = std::max(r.booked, std::abs(e.total - before));
    r.unbooked = std::max(r.unbooked, std::abs(e.total + e.contact_work - before));
    r.contact_work = e.contact_work;
    r.dissipated = e.dissipated;
  }
  return r;
}

TEST(ClothEnergyClosure, ContactWorkClosesTheLedger) {
  // RK4: from the step before the first contact to the end, the total moves by the integrator's
  // error only, which falls steeply with h (measured order ~5 on the sphere and on the ground:
  // 3.0e-4, 9.3e-6, 2.8e-7 J on the sphere without friction for h = 1, 0.5, 0.25 ms); leaving
  // contact_work out, it jumps at the landing and climbs while the cloth rests (each step's
  // projection lifts it back by 1/2 |a| h^2), an O(h) error at least 100 times larger (0.50,
  // 0.25, 0.12 J). Friction only changes velocities (into dissipated).
  for (const bool sphere : {true, false}) {
    std::vector<double> dissipated;
    for (const double friction : {0.0, 0.5}) {
      const std::vector<double> steps{1e-3, 5e-4, 2.5e-4};
      std::vector<double> booked;
      for (const double h : steps) {
        const ContactRun r = drop(sphere, friction, IntegratorType::RK4, h);
        const std::string where = std::string(sphere ? "sphere" : "ground") + " friction " +
                                  std::to_string(friction) + " h " + std::to_string(h);
        ASSERT_GT(r.first_contact, 0) << where;
        EXPECT_GT(r.contact_work, 0.0) << where;  // the obstacle lifted the cloth
        EXPECT_LT(10.0 * r.booked, r.unbooked) << where;
        EXPECT_LT(r.booked, 1e-3 * std::pow(h / 1e-3, 4.0)) << where;
        booked.push_back(r.booked);
        if (h == 5e-4) dissipated.push_back(r.dissipated);
      }
      EXPECT_GT(test::loglog_slope(steps, booked), 3.5) << (sphere ? "sphere" : "ground");
    }
    if (!sphere) {
      EXPECT_GT(dissipated[1], dissipated[0] + 0.1);  // friction stops the sliding cloth
    }
  }
}

TEST(ClothEnergyClosure, SymplecticEulerContactDriftIsItsOwnFirstOrderError) {
  // Symplectic Euler's step from rest under a constant acceleration a moves a vertex by h^2 a
  // (the exact motion: h^2 a / 2) and loses m h^2 |a|^2 / 2 of energy; in resting contact this
  // repeats every step, as large as the booked contact work and of the opposite sign. So the
  // booked total drifts by that first-order integrator error, falling like h.
  std::vector<double> steps{1e-3, 5e-4, 2.5e-4}, booked;
  for (const double h : steps) booked.push_back(drop(true, 0.0, IntegratorType::SymplecticEuler, h).booked);
  EXPECT_NEAR(test::loglog_slope(steps, booked), 1.0, 0.1);
}

TEST(ClothEnergyClosure, ContactWorkIsTheProjectionsPotentialChange) {
  // One step by hand with the Simulator's pieces: an RK4 step from the Simulator's state, the
  // collision pass, and System::potentials before and after it; the Simulator's contact_work grows
  // by that difference (to rounding of the potentials' sums).
  const auto sim = drop_scene(true, 0.5, IntegratorType::RK4, 1e-3);
  const auto rk4 = make_integrator(IntegratorType::RK4);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    State s = sim->state();
    const double work = sim->energy().contact_work;
    ASSERT_TRUE(sim->step());
    rk4->step(sim->system(), s, sim->time_step());
    const double before = sim->system().potentials(s.x).total();
    ContactLog log;
    const CollisionReport report =
        sim->collisions().resolve(s.x, s.v, sim->model().mass, sim->system().pinned_mask(), &log);
    ASSERT_TRUE((s.x.array() == sim->state().x.array()).all()) << "step " << k;
    const double change = sim->system().potentials(s.x).total() - before;
    EXPECT_NEAR(sim->energy().contact_work - work, change, 1e-13) << "step " << k;
    ASSERT_EQ(static_cast<int>(log.vertices.size()), report.contacts);
    for (const int i : log.vertices) {
      EXPECT_EQ(log.moved[static_cast<std::size_t>(i)], 1);
      EXPECT_GT((log.before.row(i) - s.x.row(i)).norm(), 0.0);
    }
    if (report.contacts > 0) ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ClothEnergyClosure, DivergenceLimitsUseTheClosedTotal) {
  // Limits far below the energy the pin and the obstacle put in: the ledger total (with their
  // work) stays inside them; without the new terms it would leave them.
  {
    const DrivenBob bob;
    Simulator sim(bob.model(), ForceField{Vec3(0.0, 0.0, -kG)}, IntegratorType::RK4, 1e-3);
    sim.limits().energy_growth = sim.limits().energy_loss = 0.01;
    double without = 0.0;
    for (int k = 0; k < 2000; ++k) {
      ASSERT_TRUE(sim.step()) << sim.status().message();
      without = std::max(without, std::abs(sim.energy().total + sim.energy().pin_work - sim.initial_total()));
    }
    EXPECT_GT(without, 0.05 * sim.energy_scale());
  }
  const auto sim = drop_scene(true, 0.0, IntegratorType::RK4, 1e-3);
  sim->limits().energy_growth = sim->limits().energy_loss = 1e-3;
  double without = 0.0;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(sim->step()) << sim->status().message();
    without = std::max(without, std::abs(sim->energy().total + sim->energy().contact_work - sim->initial_total()));
  }
  EXPECT_GT(without, 0.01 * sim->energy_scale());
}

TEST(ClothEnergyClosure, VertexForceIsTheRowOfForces) {
  // System::vertex_force against forces(), every vertex of a jittered grid in wind with lift,
  // gusts, air damping and spring damping.
  test::HandGrid g;
  g.kd = 0.3;
  const Model model = test::jittered_grid(g, 7u, 0.02);
  // gravity, wind (m/s), air density, drag, lift, gust amplitude and frequency (Hz), air damping
  const ForceField field{Vec3(0.0, 0.0, -9.81), Vec3(1.0, -0.5, 2.0), 1.2, 1.2, 0.4, 0.3, 1.5, 0.2};
  const System system(model, field);
  Points f(model.x0.rows(), 3);
  const double t = 0.37;
  system.forces(t, model.x0, model.v0, f);
  for (int i = 0; i < model.num_vertices(); ++i) {
    const Vec3 fi = system.vertex_force(t, model.x0, model.v0, i);
    EXPECT_LT((fi - f.row(i).transpose()).norm(), 1e-12 * (1.0 + f.row(i).norm())) << "vertex " << i;
  }
}

TEST(ClothEnergyClosure, SameLedgerForOneAndTwoThreads) {
  // The contact and pin work are sums in a fixed order: bitwise the same for any thread count.
  // The cloth starts 0.1 m deep in the sphere: the first pass moves more than 1024 vertices (the
  // contact work's parallel blocks).
  test::HandGrid g;
  g.nx = g.ny = 65;  // 4225 vertices: the parallel paths are taken
  g.spacing = 1.0 / 64.0;
  g.z = 0.4;
  g.kd = 0.1;
  Model model = test::hand_grid(g);
  const Vec3 center(0.5, 0.5, 0.0);
  int inside = 0;
  for (Eigen::Index i = 0; i < model.x0.rows(); ++i) inside += (model.x0.row(i).transpose() - center).norm() < 0.505;
  EXPECT_GT(inside, 1024);
  model.pin_paths.resize(model.pinned.size());
  const Vec3 start = model.x0.row(model.pinned[0]).transpose();
  model.pin_paths[0] = [start](double t) { return Vec3(start + Vec3(0.0, 0.0, 0.05 * std::sin(9.0 * t))); };
  const int saved = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    auto sim = std::make_unique<Simulator>(model, ForceField{}, IntegratorType::SymplecticEuler, 2e-4);
    sim->collisions().thickness = 0.005;
    sim->collisions().add(make_sphere(center, 0.5));
    sim->run(20);
    return sim;
  };
  const auto one = run(1);
  const auto two = run(2);
  omp_set_num_threads(saved);
  EXPECT_GT(one->energy().contact_work, 0.0);
  EXPECT_NE(one->energy().pin_work, 0.0);
  EXPECT_EQ(one->energy().contact_work, two->energy().contact_work);
  EXPECT_EQ(one->energy().pin_work, two->energy().pin_work);
}

}  // namespace
}  // namespace animkit::cloth
