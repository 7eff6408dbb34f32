// Simulator: runs an Integrator on a System step by step, resolves collisions after each step,
// keeps the energy ledger and detects divergence. The states before a divergence stay valid.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cloth/collision.h"
#include "cloth/integrator.h"
#include "cloth/ledger.h"

namespace animkit::cloth {

/// One row of the energy ledger (J unless stated).
struct EnergyRecord {
  double time = 0.0;           ///< s
  double kinetic = 0.0;        ///< 1/2 sum m |v|^2
  std::array<double, kSpringTypeCount> spring{0.0, 0.0, 0.0};  ///< structural, shear, bend
  double gravity = 0.0;        ///< -sum m g.x
  double wind_work = 0.0;      ///< work done by the wind since t = 0 (accumulated)
  double dissipated = 0.0;     ///< energy removed by damping and friction since t = 0 (accumulated)
  /// Energy the obstacles put into the cloth by moving vertices out of them since t = 0
  /// (accumulated, signed): per step, the change of spring + gravity caused by the collision
  /// pass's position projection (the kinetic energy it removes is in `dissipated`). 0 without
  /// obstacles.
  double contact_work = 0.0;
  /// Work done on the cloth by driven pins since t = 0 (accumulated, signed): the trapezoid rule
  /// over steps of P = sum over driven pins of f_pin . v_pin, f_pin = m a_pin - f_i(x, v) the
  /// force the pin exerts (a_pin its path's acceleration, f_i the net spring, damping, gravity,
  /// wind and air-damping force on the vertex). Exactly 0 when no pin is driven.
  double pin_work = 0.0;
  /// kinetic + spring + gravity + dissipated - wind_work - contact_work - pin_work (conserved)
  double total = 0.0;
  double relative_drift = 0.0; ///< |total - total_0| / max(|total_0|, energy scale)
  double max_strain = 0.0;
  int iterations = 0;          ///< solver iterations of the step that produced this record
  double residual = 0.0;
};

struct DivergenceLimits {
  /// Stop when the ledger total rises above total_0 + energy_growth * scale (an unstable
  /// integration pumps energy in).
  double energy_growth = 1e3;
  /// Stop when the ledger total falls below total_0 - energy_loss * scale (numerical dissipation of
  /// a stable implicit run stays far below the scale; a state thrown far down by a blow-up does not).
  double energy_loss = 1e3;
  double max_strain = 10.0;    ///< stop when some spring is stretched beyond this strain
};

/// Status of a run.
struct RunStatus {
  bool diverged = false;
  long step = -1;       ///< the step at which divergence was detected
  double time = 0.0;    ///< its time (s)
  std::string cause;    ///< "non-finite state", "energy growth ...", "strain ..."
  /// "ok" or "diverged at step k (t = ...): cause"
  std::string message() const;
};

class Simulator {
public:
  /// Takes the model by value (validated), the force field, the integrator and step size h (s).
  Simulator(Model model, const ForceField& field, IntegratorType integrator, double h,
            const IntegratorOptions& options = {});
  // system_ refers to model_: a Simulator is neither copied nor moved.
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Model& model() const { return model_; }
  const System& system() const { return system_; }
  const State& state() const { return state_; }
  double time_step() const { return h_; }
  long steps_taken() const { return steps_; }
  CollisionSet& collisions() { return collisions_; }
  DivergenceLimits& limits() { return limits_; }

  /// Advances one step; returns false (and leaves state() at the last valid state) on divergence.
  bool step();
  /// Advances up to n steps; stops early on divergence. Returns the number of steps taken.
  long run(long n);
  const RunStatus& status() const { return status_; }
  /// Ledger entry of the current state.
  const EnergyRecord& energy() const { return energy_; }
  const StepReport& last_report() const { return report_; }
  /// The energy scale of the divergence limits (J; see simulator.cpp) and the initial ledger total.
  double energy_scale() const { return energy_scale_; }
  double initial_total() const { return total0_; }

private:
  // Ledger terms of state_ (one pass over springs and vertices, cloth/ledger.h); the dissipation
  // rate at state_ goes to *dissipation_rate, whether x and v are finite to *finite. With copy,
  // the pass also copies state_.x and state_.v into staging_.
  EnergyRecord measure(const StepReport& report, double* dissipation_rate, bool* finite,
                       bool copy);
  // Power of the driven pins at state_ (W; see EnergyRecord::pin_work), O(pin degrees).
  double pin_power() const;
  // Change of spring + gravity energy by the last collision pass (J), from contact_log_: the
  // springs incident to the moved vertices (each once) and their gravity potential.
  double projection_energy() const;

  Model model_;
  System system_;
  std::unique_ptr<Integrator> integrator_;
  Ledger ledger_;  // packs model_'s springs: model_ is not changed after construction
  CollisionSet collisions_;
  DivergenceLimits limits_;
  // Rollback without a copy per step: backup_ is the last valid state (state_ before the step);
  // the ledger pass after a step copies the new state into staging_, and an accepted step swaps
  // staging_ and backup_. A rejected step (or an exception in the integrator) copies backup_
  // back into state_.
  State state_;
  State backup_;
  State staging_;
  double h_;
  long steps_ = 0;
  RunStatus status_;
  EnergyRecord energy_;
  double energy_scale_ = 0.0;
  double total0_ = 0.0;            // ledger total of the initial state
  double wind_power_ = 0.0;        // wind power at state_ (for the trapezoid rule)
  double dissipation_rate_ = 0.0;  // dissipation rate at state_
  std::vector<std::size_t> driven_;  // entries k of model_.pinned with a path (built once)
  double pin_power_ = 0.0;          // pin power at state_ (for the trapezoid rule)
  ContactLog contact_log_;          // the vertices the last collision pass moved
  // The System's vertex-to-spring incidence with each vertex's entries reordered (springs to
  // higher vertices first, incident_upper_[i] of them): the other vertex, 1/2 ks and 2 l0 of
  // each entry, built once, read in sequence by projection_energy.
  std::vector<int> incident_other_, incident_upper_;
  std::vector<double> incident_half_ks_, incident_twice_rest_;
  StepReport report_;
};

}  // namespace animkit::cloth
