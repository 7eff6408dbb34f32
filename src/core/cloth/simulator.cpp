// Simulator: integrator step, collisions, energy ledger and divergence detection
// (see cloth/simulator.h).
//
// Energy ledger. After every step, with E_k = 1/2 sum m |v|^2 kinetic (pinned vertices
// included), E_s = sum 1/2 ks (|p1 - p2| - l0)^2 spring (by type), E_g = -sum m g.x
// gravitational potential, and accumulated since t = 0 the wind work W, the dissipated energy
// D, the contact work W_c and the pin work W_p:
//   W   += h/2 (P_wind(t_n) + P_wind(t_{n+1})),
//   D   += h/2 (R(t_n) + R(t_{n+1})) + K_c,
//   W_c += (E_s + E_g)(x after the collision pass) - (E_s + E_g)(x before it),
//   W_p += h/2 (P_pin(t_n) + P_pin(t_{n+1})),
// (trapezoid rule; P_wind = System::wind_power, R = System::dissipation_rate, K_c the kinetic
// energy the collision pass removes, CollisionReport::friction_dissipated), and
//   total = E_k + E_s + E_g + D - W - W_c - W_p,
// which is constant for the exact motion: with the lecture's forces f = f_spring (elastic and
// damping) + m g + wind + air damping and m a = f on the free vertices (the lecture counts
// collisions with gravity and wind among the external forces: like the wind's, the work of the
// contacts and of the pins, which act from outside the mass-spring system, is booked),
//   d/dt (E_k + E_s + E_g) = P_wind - R + P_pin,
//   P_pin = sum over driven pins p of f_pin . v_p,  f_pin = m_p a_p - f_p(x, v, t),
// f_pin the force the pin must exert so that its vertex follows its path (a_p the path's
// acceleration, pin_acceleration(); v_p its velocity, set by apply_pins; f_p the net force on
// the vertex, System::vertex_force). A fixed pin has v_p = 0 and does no work: the pin work of a
// model without driven pins is exactly 0 (not evaluated). The collision pass (CollisionSet::
// resolve after the integrator's step) is an instantaneous map of the state: it moves vertices
// out of obstacles, which changes E_s + E_g by the work of the contact forces along the
// displacement (W_c, positive when the obstacle lifts the cloth or stretches its springs), and
// cuts their velocities (K_c >= 0 into D). Both are booked exactly (to rounding), so what the
// total still changes by is the integrator's error (and the trapezoid rule's, O(h^2), for W, D
// and W_p). W_c is evaluated from the ContactLog of the pass: per moved vertex i, -m_i g.(x_i -
// x_i,before), and per spring incident to a moved vertex (once: by its lower moved end)
// 1/2 ks (l - l_before)(l + l_before - 2 l0), with l_before from the positions before the pass,
// through a copy of the System's incidence made once per Simulator (the springs to higher
// vertices first, with their 1/2 ks and 2 l0). The sum runs over fixed blocks of the moved
// vertices (in parallel from 1025 on) and, within a block, in 8 lanes (term k of a batch in lane
// k mod 8, the AVX-512 kernel's order, which the scalar kernel follows), blocks combined in order:
// bitwise independent of the thread count. Its cost is that of the incident springs: nothing
// without obstacles, or when no vertex moved (W_c is then unchanged; 0 without obstacles);
// about 50 ns per moved vertex (a 64 x 64 cloth on a sphere, 2700 vertices in contact: symplectic
// Euler steps of 197 us grow to 340 us on one thread). The pin power costs one vertex_force per
// driven pin and step (not evaluated without driven pins).
//
// Divergence. A step is rejected (state() stays the last valid state) when
// - x or v has a non-finite entry ("non-finite state"),
// - the largest spring strain exceeds limits().max_strain ("strain ..."), or
// - total - total_0 > limits().energy_growth * scale ("energy growth ..."), or
// - total_0 - total > limits().energy_loss * scale ("energy loss ...").
// (total the ledger total above, contact and pin work included: a cloth landing on an obstacle or
// shaken by a driven pin keeps it, and only an unstable integration moves it). The two limits
// are separate so that a study can catch the small energy gain of a weakly unstable
// explicit step without flagging the large numerical dissipation of a stable implicit one.
// The scale is a translation-invariant energy of the initial configuration,
//   scale = E_k(0) + E_s(0) + M |g| L + 1/2 M |w|^2 (1 + |gust|)^2 + sum_s 1/2 ks_s (0.1 l0_s)^2,
// M the total mass, L the diagonal of the initial bounding box, w the mean wind: the kinetic and
// elastic energy present, the energy gravity can release over the model's size, the wind's kinetic
// energy scale, and the elastic energy of a 10% strain of every spring. A cloth that falls or swings
// under gravity changes E_k, E_s and E_g by amounts of order M |g| L and keeps the total (up to
// the integrator's error), so it stays far below the limit wherever it is placed (the height of
// the origin does not enter); an unstable integration grows the total exponentially and crosses
// any fixed multiple of the scale within a few e-foldings.
//
// Rollback. The integrators advance the state in place, so the state before a step must be kept:
// backup_ is that state. The ledger pass after a step (cloth::Ledger) copies the new state into
// staging_ while it reads it for the energy terms, and an accepted step swaps staging_ and backup_
// (O(1)); a rejected step, or an exception in the integrator or the collision pass, copies
// backup_ back into state_. No separate copy per step.
#include "cloth/simulator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "cloth/ledger.h"
#include "common/cpu_features.h"
#include "common/error.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace animkit::cloth {

std::string RunStatus::message() const {
  if (!diverged) return "ok";
  std::ostringstream os;
  os.precision(9);
  os << "diverged at step " << step << " (t = " << time << "): " << cause;
  return os.str();
}

namespace {

// Row of the first non-finite entry of x or v, or -1.
Eigen::Index first_non_finite(const Points& x, const Points& v) {
  if (x.allFinite() && v.allFinite()) return -1;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (!x.row(i).allFinite() || !v.row(i).allFinite()) return i;
  }
  return -1;
}

}  // namespace

Simulator::Simulator(Model model, const ForceField& field, IntegratorType integrator, double h,
                     const IntegratorOptions& options)
    : model_(std::move(model)),
      system_(model_, field),  // validates the model and the field
      integrator_(make_integrator(integrator, options)),
      ledger_(system_),
      h_(h) {
  require(std::isfinite(h) && h > 0.0, "Simulator: time step h = ", h,
          " must be positive and finite");
  state_.x = model_.x0;
  state_.v = model_.v0;
  state_.t = 0.0;
  apply_pins(system_, 0.0, state_);
  backup_ = state_;
  staging_ = state_;

  wind_power_ = system_.wind_power(0.0, state_.x, state_.v);
  for (std::size_t k = 0; k < model_.pin_paths.size(); ++k) {
    if (model_.pin_paths[k]) driven_.push_back(k);
  }
  // The System's incidence reordered per vertex, springs to higher vertices first, with their
  // 1/2 ks and 2 l0 (for projection_energy).
  const std::size_t entries = 2 * model_.springs.size();
  incident_other_.resize(entries);
  incident_half_ks_.resize(entries);
  incident_twice_rest_.resize(entries);
  incident_upper_.assign(static_cast<std::size_t>(model_.num_vertices()), 0);
  for (int i = 0; i < model_.num_vertices(); ++i) {
    const System::Incidence inc = system_.incident_springs(i);
    auto e = static_cast<std::size_t>(inc.first);
    for (const bool upper : {true, false}) {
      for (int k = 0; k < inc.count; ++k) {
        if ((inc.other[k] > i) != upper) continue;
        const auto s = static_cast<std::size_t>(inc.spring[k]);
        incident_other_[e] = inc.other[k];
        incident_half_ks_[e] = 0.5 * model_.springs.ks[s];
        incident_twice_rest_[e] = 2.0 * model_.springs.rest_length[s];
        ++e;
        if (upper) ++incident_upper_[static_cast<std::size_t>(i)];
      }
    }
  }
  pin_power_ = pin_power();
  bool finite = true;
  energy_ = measure(StepReport{}, &dissipation_rate_, &finite, false);
  energy_.total = energy_.kinetic + energy_.spring[0] + energy_.spring[1] + energy_.spring[2] +
                  energy_.gravity;
  total0_ = energy_.total;

  const double total_mass = model_.mass.sum();
  const double size = model_.num_vertices() > 0
                          ? (model_.x0.colwise().maxCoeff() - model_.x0.colwise().minCoeff()).norm()
                          : 0.0;
  const double gust = 1.0 + std::abs(field.gust_amplitude);
  double elastic = 0.0;
  for (std::size_t s = 0; s < model_.springs.size(); ++s) {
    const double l0 = 0.1 * model_.springs.rest_length[s];
    elastic += 0.5 * model_.springs.ks[s] * l0 * l0;
  }
  energy_scale_ = energy_.kinetic + energy_.spring[0] + energy_.spring[1] + energy_.spring[2] +
                  total_mass * field.gravity.norm() * size +
                  0.5 * total_mass * field.wind.squaredNorm() * gust * gust + elastic;
  if (!(energy_scale_ > 0.0)) energy_scale_ = std::numeric_limits<double>::min();
  energy_.relative_drift = 0.0;
}

EnergyRecord Simulator::measure(const StepReport& report, double* dissipation_rate, bool* finite,
                                bool copy) {
  const LedgerTerms terms = copy ? ledger_.terms(state_.x, state_.v, &staging_.x, &staging_.v)
                                 : ledger_.terms(state_.x, state_.v);
  *finite = terms.finite;
  EnergyRecord r;
  r.time = state_.t;
  r.kinetic = terms.kinetic;
  r.spring = terms.spring;
  r.gravity = terms.gravity;
  r.max_strain = terms.max_strain;
  *dissipation_rate = terms.dissipation_rate;
  r.iterations = report.iterations;
  r.residual = report.residual;
  return r;
}

double Simulator::pin_power() const {
  double power = 0.0;
  for (const std::size_t k : driven_) {
    const int p = model_.pinned[k];
    const Vec3 force = model_.mass[p] * pin_acceleration(model_, k, state_.t) -
                       system_.vertex_force(state_.t, state_.x, state_.v, p);
    power += force.dot(state_.v.row(p).transpose());
  }
  return power;
}

namespace {

// Springs whose energy change 1/2 ks (l - l_b)(l + l_b - 2 l0) is summed together: their squared
// lengths after (d2) and before (b2) the collision pass, so that the square roots run 8 at a time.
struct SpringBatch {
  static constexpr int kSize = 256;  // a multiple of the 8 lanes
  alignas(64) double d2[kSize], b2[kSize], weight[kSize], twice_rest[kSize];
  int n = 0;
};

// Sum of the batch's terms in 8 lanes (term k into lane k mod 8, lanes summed 0..7 in order),
// so that the scalar and the AVX-512 kernel agree bitwise (no contraction into FMA).
double batch_sum_scalar(const SpringBatch& b) {
  double lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (int k = 0; k < b.n; ++k) {
    const double l = std::sqrt(b.d2[k]), lb = std::sqrt(b.b2[k]);
    lane[k % 8] += b.weight[k] * (l - lb) * (l + lb - b.twice_rest[k]);
  }
  double sum = 0.0;
  for (const double x : lane) sum += x;
  return sum;
}

#if defined(__x86_64__)
__attribute__((target("avx512f"), optimize("fp-contract=off"))) double batch_sum_avx512(
    SpringBatch& b) {
  for (int k = b.n; k % 8 != 0; ++k) {  // pad the last vector with zero terms
    b.d2[k] = b.b2[k] = b.weight[k] = b.twice_rest[k] = 0.0;
  }
  __m512d acc = _mm512_setzero_pd();
  for (int k = 0; k < b.n; k += 8) {
    const __m512d l = _mm512_maskz_sqrt_pd(0xFF, _mm512_load_pd(b.d2 + k));
    const __m512d lb = _mm512_maskz_sqrt_pd(0xFF, _mm512_load_pd(b.b2 + k));
    const __m512d term = _mm512_mul_pd(
        _mm512_mul_pd(_mm512_load_pd(b.weight + k), _mm512_sub_pd(l, lb)),
        _mm512_sub_pd(_mm512_add_pd(l, lb), _mm512_load_pd(b.twice_rest + k)));
    acc = _mm512_add_pd(acc, term);
  }
  alignas(64) double lane[8];
  _mm512_store_pd(lane, acc);
  double sum = 0.0;
  for (const double x : lane) sum += x;
  return sum;
}

bool have_avx512() {
  static const bool yes = cpu_allows(CpuFeature::Avx512f);
  return yes;
}
#endif

// The batch's energy change (J); empties it.
double flush(SpringBatch& b) {
  if (b.n == 0) return 0.0;
#if defined(__x86_64__)
  const double sum = have_avx512() ? batch_sum_avx512(b) : batch_sum_scalar(b);
#else
  const double sum = batch_sum_scalar(b);
#endif
  b.n = 0;
  return sum;
}

}  // namespace

double Simulator::projection_energy() const {
  // Every spring incident to a moved vertex, once: from its lower moved end. Per moved vertex i,
  // the springs to higher vertices j (positions before the pass from the log, which holds every
  // vertex), then those to lower j that did not move (j that moved booked them; in a contact
  // patch that branch is predictable). The moved vertices are cut into at most
  // kBlocks blocks of at least kBlockMin, depending only on their number, summed in parallel and
  // combined in order: the result does not depend on the thread count.
  constexpr int kBlocks = 8;
  constexpr std::size_t kBlockMin = 1024;
  const ContactLog& log = contact_log_;
  const Vec3 g = system_.field().gravity;
  const double* x[3];
  const double* before[3];
  for (int c = 0; c < 3; ++c) {
    x[c] = state_.x.data() + c * state_.x.outerStride();
    before[c] = log.before.data() + c * log.before.outerStride();
  }
  const std::uint8_t* moved = log.moved.data();
  const std::size_t count = log.vertices.size();
  const std::size_t block = std::max(kBlockMin, (count + kBlocks - 1) / kBlocks);
  const int blocks = static_cast<int>((count + block - 1) / block);
  std::array<double, kBlocks> partial{};
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (int bi = 0; bi < blocks; ++bi) {
    double gravity = 0.0, springs = 0.0;
    SpringBatch batch;
    auto add = [&](double d2, double b2, std::size_t e) {
      const int n = batch.n;
      batch.d2[n] = d2;
      batch.b2[n] = b2;
      batch.weight[n] = incident_half_ks_[e];
      batch.twice_rest[n] = incident_twice_rest_[e];
      if (++batch.n == SpringBatch::kSize) springs += flush(batch);
    };
    const std::size_t stop = std::min(count, (static_cast<std::size_t>(bi) + 1) * block);
    for (std::size_t v = static_cast<std::size_t>(bi) * block; v < stop; ++v) {
      const int i = log.vertices[v];
      const double xi[3] = {x[0][i], x[1][i], x[2][i]};
      const double bi_[3] = {before[0][i], before[1][i], before[2][i]};
      gravity -= model_.mass[i] *
                 (g[0] * (xi[0] - bi_[0]) + g[1] * (xi[1] - bi_[1]) + g[2] * (xi[2] - bi_[2]));
      const System::Incidence inc = system_.incident_springs(i);
      const auto first = static_cast<std::size_t>(inc.first);
      const std::size_t upper =
          first + static_cast<std::size_t>(incident_upper_[static_cast<std::size_t>(i)]);
      const std::size_t end = first + static_cast<std::size_t>(inc.count);
      for (std::size_t e = first; e < end; ++e) {
        const int j = incident_other_[e];
        if (e >= upper && moved[j]) continue;  // a lower j that moved booked it
        double d2 = 0.0, b2 = 0.0;
        for (int c = 0; c < 3; ++c) {
          const double d = xi[c] - x[c][j];
          const double b = bi_[c] - before[c][j];
          d2 += d * d;
          b2 += b * b;
        }
        add(d2, b2, e);
      }
    }
    partial[static_cast<std::size_t>(bi)] = gravity + (springs + flush(batch));
  }
  double change = 0.0;
  for (int bi = 0; bi < blocks; ++bi) change += partial[static_cast<std::size_t>(bi)];
  return change;
}

bool Simulator::step() {
  if (status_.diverged) return false;
  require(limits_.energy_growth > 0.0, "Simulator: limits().energy_growth = ",
          limits_.energy_growth, " must be positive");
  require(limits_.energy_loss > 0.0, "Simulator: limits().energy_loss = ", limits_.energy_loss,
          " must be positive");
  require(limits_.max_strain > 0.0, "Simulator: limits().max_strain = ", limits_.max_strain,
          " must be positive");
  // backup_ holds state_ (the last valid state).
  StepReport report;
  CollisionReport contact;
  try {
    report = integrator_->step(system_, state_, h_);
    if (!collisions_.empty()) {
      contact = collisions_.resolve(state_.x, state_.v, model_.mass, system_.pinned_mask(),
                                    &contact_log_);
    }
  } catch (...) {
    state_ = backup_;
    throw;
  }

  const long k = steps_ + 1;
  auto reject = [&](const std::string& cause) {
    status_.diverged = true;
    status_.step = k;
    status_.time = state_.t;
    status_.cause = cause;
    state_ = backup_;
    return false;
  };

  // One ledger pass: the terms, the finiteness of the state, and its copy into staging_.
  double dissipation_rate = 0.0;
  bool finite = true;
  EnergyRecord r = measure(report, &dissipation_rate, &finite, true);
  if (!finite) {
    std::ostringstream os;
    os << "non-finite state (vertex " << first_non_finite(state_.x, state_.v) << ")";
    return reject(os.str());
  }

  const double dt = state_.t - backup_.t;
  const double wind_power = system_.wind_power(state_.t, state_.x, state_.v);
  r.wind_work = energy_.wind_work + 0.5 * dt * (wind_power_ + wind_power);
  r.dissipated = energy_.dissipated + 0.5 * dt * (dissipation_rate_ + dissipation_rate) +
                 contact.friction_dissipated;
  r.contact_work = energy_.contact_work + (contact.contacts > 0 ? projection_energy() : 0.0);
  const double pin_power = driven_.empty() ? 0.0 : this->pin_power();
  r.pin_work = energy_.pin_work + (driven_.empty() ? 0.0 : 0.5 * dt * (pin_power_ + pin_power));
  r.total = r.kinetic + r.spring[0] + r.spring[1] + r.spring[2] + r.gravity + r.dissipated -
            r.wind_work - r.contact_work - r.pin_work;
  const double drift = std::abs(r.total - total0_);
  r.relative_drift = drift / std::max(std::abs(total0_), energy_scale_);

  if (!(r.max_strain <= limits_.max_strain)) {
    std::ostringstream os;
    os.precision(6);
    os << "strain " << r.max_strain << " exceeds limit " << limits_.max_strain;
    return reject(os.str());
  }
  const double rise = r.total - total0_;
  if (!(rise <= limits_.energy_growth * energy_scale_)) {
    std::ostringstream os;
    os.precision(6);
    os << "energy growth: total energy rose by " << rise << " J, more than "
       << limits_.energy_growth << " times the energy scale " << energy_scale_ << " J";
    return reject(os.str());
  }
  if (!(-rise <= limits_.energy_loss * energy_scale_)) {
    std::ostringstream os;
    os.precision(6);
    os << "energy loss: total energy fell by " << -rise << " J, more than "
       << limits_.energy_loss << " times the energy scale " << energy_scale_ << " J";
    return reject(os.str());
  }

  backup_.x.swap(staging_.x);  // O(1): the new state's copy becomes the backup
  backup_.v.swap(staging_.v);
  backup_.t = state_.t;
  steps_ = k;
  energy_ = r;
  report_ = report;
  wind_power_ = wind_power;
  dissipation_rate_ = dissipation_rate;
  pin_power_ = pin_power;
  return true;
}

long Simulator::run(long n) {
  long taken = 0;
  while (taken < n && step()) ++taken;
  return taken;
}

}  // namespace animkit::cloth
