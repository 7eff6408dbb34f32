// Time integrators for a mass-spring System, all advancing the same State with the same forces.
#pragma once

#include <limits>
#include <memory>
#include <string>

#include "cloth/forces.h"

namespace animkit::cloth {

/// State of the system at time t: positions and velocities, #V by 3 each.
struct State {
  Points x;
  Points v;
  double t = 0.0;
};

enum class IntegratorType {
  ExplicitEuler,    ///< lecture: v_{n+1} = v_n + a_n h, p_{n+1} = p_n + v_n h
  SymplecticEuler,  ///< v_{n+1} = v_n + a_n h, p_{n+1} = p_n + v_{n+1} h
  RK4,              ///< the lecture's four stages
  ImplicitEuler,    ///< backward Euler: Baraff-Witkin linearized step, or Newton with line search
  LocalGlobal       ///< Liu, Bargteil, O'Brien, Kavan 2013: implicit Euler as a minimization
};
const char* to_string(IntegratorType type);
/// Parses "ExplicitEuler", "SymplecticEuler", "RK4", "ImplicitEuler", "LocalGlobal"
/// (case-insensitive); throws animkit::Error naming the unknown value.
IntegratorType integrator_from_string(const std::string& name);

/// How ImplicitEuler solves its step.
enum class ImplicitSolve {
  BaraffWitkinCG,      ///< one linearized step, (M - h dfdv - h^2 dfdx) dv = h (f + h dfdx v), CG
  BaraffWitkinDirect,  ///< the same linear system, sparse direct (LDLT)
  Newton               ///< full Newton on the backward Euler equations with a backtracking line search
};

struct IntegratorOptions {
  ImplicitSolve implicit_solve = ImplicitSolve::BaraffWitkinCG;
  int max_iterations = 10;      ///< Newton / local-global iterations, CG iterations cap is separate
  double tolerance = 1e-10;     ///< relative residual (Newton, CG) or relative objective change
  int cg_max_iterations = 1000;
};

/// What one step did.
struct StepReport {
  int iterations = 0;  ///< solver iterations (0 for explicit methods)
  double residual = 0.0;  ///< final residual or relative objective change (0 for explicit)
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< local/global objective
  bool converged = true;
  std::string stop_reason;  ///< "explicit", "tolerance", "max iterations", ...
};

/// Interface of every integrator. An integrator may keep caches (factorizations, scratch arrays)
/// between steps; it must not allocate in step() once warmed up for a given system size.
/// Pinned vertices: after step(), x of pinned[k] equals model.pin_position(k, t + h) and its
/// velocity is the path's velocity (0 for a fixed pin).
class Integrator {
public:
  virtual ~Integrator() = default;
  virtual IntegratorType type() const = 0;
  /// Advances `state` by h > 0 (s) and returns what the step did.
  virtual StepReport step(const System& system, State& state, double h) = 0;
  /// Drops cached factorizations (call when h, stiffness, pins or topology change).
  virtual void invalidate() {}
};

std::unique_ptr<Integrator> make_integrator(IntegratorType type,
                                            const IntegratorOptions& options = {});

/// Sets pinned vertices of `state` to their prescribed positions and velocities at time t.
void apply_pins(const System& system, double t, State& state);

/// Acceleration (m/s^2) of pinned[k] of `model` at time t: the second central difference
/// (p(t + d) - 2 p(t) + p(t - d)) / d^2 of its path, d = eps^(1/4) max(1, |t|) (truncation
/// O(d^2) and round-off O(eps / d^2) balance near 1e-8 relative to the path's scale); zero for a
/// fixed pin. For the work of driven pins (Simulator's ledger).
Vec3 pin_acceleration(const Model& model, std::size_t k, double t);

}  // namespace animkit::cloth
