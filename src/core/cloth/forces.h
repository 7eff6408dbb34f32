// Forces on a mass-spring Model: the lecture's damped spring, gravity, wind (aerodynamic drag and
// lift per triangle from the relative velocity, optional gusts) and air damping; their Jacobians
// for the implicit integrators; and the potential energies for the energy ledger.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/SparseCore>

#include "cloth/kernels_runs.h"
#include "cloth/model.h"

namespace animkit::cloth {

/// External force field. SI units.
struct ForceField {
  Vec3 gravity{0.0, 0.0, -9.81};    ///< gravitational acceleration (m/s^2)
  Vec3 wind{0.0, 0.0, 0.0};         ///< mean wind velocity (m/s)
  double air_density = 1.2;         ///< rho (kg/m^3) in the aerodynamic force
  double drag_coefficient = 0.0;    ///< C_d: f_drag = -1/2 rho C_d A |v_n| v_n per triangle
  double lift_coefficient = 0.0;    ///< C_l: lift perpendicular to the relative velocity,
                                    ///< f_lift = 1/2 rho C_l A u_n (|u| n - (u_n/|u|) u) with u the
                                    ///< air velocity relative to the triangle, u_n = u.n
  double gust_amplitude = 0.0;      ///< relative amplitude of wind gusts (0 = steady)
  double gust_frequency = 0.0;      ///< gust frequency (Hz)
  double air_damping = 0.0;         ///< c (1/s): f = -c m v per vertex

  /// Wind velocity at time t (gusts included): wind (1 + gust_amplitude sin(2 pi gust_frequency t)).
  Vec3 wind_at(double t) const;
};

/// Spring potential energy split by SpringType, plus the gravitational potential (J).
struct Potentials {
  std::array<double, kSpringTypeCount> spring{0.0, 0.0, 0.0};
  double gravity = 0.0;
  double total() const { return spring[0] + spring[1] + spring[2] + gravity; }
};

/// A Model together with its ForceField: everything an integrator needs to evaluate f(x, v, t).
/// The model must outlive the System. Methods are thread-safe (const) and do not allocate
/// when the output arguments already have the right size.
/// forces() and spring_forces() read the springs' rest lengths, ks and kd from a copy in the
/// order of the spring runs, taken by the constructor: after changing Model::springs'
/// rest_length, ks or kd in place, call refresh_springs() (the other methods read the Model
/// directly). Adding or removing springs needs a new System (forces() then throws).
class System {
public:
  System(const Model& model, const ForceField& field);

  const Model& model() const { return *model_; }
  const ForceField& field() const { return field_; }
  int num_vertices() const { return model_->num_vertices(); }
  const Eigen::VectorXd& mass() const { return model_->mass; }
  const Eigen::VectorXd& inverse_mass() const { return inv_mass_; }  ///< 0 for pinned vertices
  const std::vector<std::uint8_t>& pinned_mask() const { return pinned_mask_; }

  /// f (#V by 3) = spring forces (lecture: f1 = -[ks(|p1-p2| - l0) + kd (v1-v2).(p1-p2)/|p1-p2|]
  /// (p1-p2)/|p1-p2|, f2 = -f1) + gravity m g + wind + air damping, at time t. A zero-length spring
  /// contributes no force (no NaN). Forces on pinned vertices are computed like any other.
  void forces(double t, PointsCRef x, PointsCRef v, PointsRef f) const;
  /// Copies the Model's spring rest lengths, ks and kd again (after in-place changes) for
  /// forces() and spring_forces(). Not thread-safe against concurrent force evaluations.
  void refresh_springs();
  /// Spring forces only (no external forces).
  void spring_forces(PointsCRef x, PointsCRef v, PointsRef f) const;
  /// External forces only (gravity, wind, air damping).
  void external_forces(double t, PointsCRef x, PointsCRef v, PointsRef f) const;

  /// Analytic Jacobians of forces(t, x, v): dfdx = df/dx and dfdv = df/dv, each 3#V by 3#V with
  /// the unknown of vertex i, component d at index 3*i + d. Spring and air-damping terms are exact;
  /// the wind term is treated as constant in x (its dependence on v is included).
  void force_jacobians(double t, PointsCRef x, PointsCRef v, Eigen::SparseMatrix<double>& dfdx,
                       Eigen::SparseMatrix<double>& dfdv) const;

  /// Elastic potential 1/2 ks (|p1-p2| - l0)^2 by spring type, and gravitational potential
  /// -sum m g.x (J).
  Potentials potentials(PointsCRef x) const;
  /// Rate of energy dissipated by spring damping and air damping at (x, v) (W, >= 0).
  double dissipation_rate(PointsCRef x, PointsCRef v) const;
  /// Power delivered by the wind at time t (W).
  double wind_power(double t, PointsCRef x, PointsCRef v) const;
  /// Largest |l - l0| / l0 over springs with l0 > 0.
  double max_strain(PointsCRef x) const;

  /// Net force (N) on vertex i at time t: row i of forces(t, x, v) (x, v #V by 3), i.e. the
  /// lecture's spring force of each spring incident to i (elastic and damping), m_i g, the air
  /// damping -c m_i v_i and one third of the wind force of each triangle incident to i, from i's
  /// incident springs and triangles only (O(degree); the same terms as forces(), summed in
  /// another order, so equal to it up to rounding). Reads the Model's spring parameters. For
  /// the work of driven pins (Simulator).
  Vec3 vertex_force(double t, PointsCRef x, PointsCRef v, int i) const;

  /// The springs incident to one vertex: spring[k] (index into Model::springs) joins the vertex
  /// to other[k], k < count, in increasing spring order; they are the entries [first,
  /// first + count) of the incidence of all vertices (2 #springs entries, vertex by vertex).
  struct Incidence {
    const int* spring = nullptr;
    const int* other = nullptr;
    int count = 0;
    int first = 0;
  };
  /// The springs incident to vertex i (0 <= i < #V; not checked), from the CSR incidence built
  /// by the constructor (valid while the System lives).
  Incidence incident_springs(int i) const {
    const int begin = spring_offsets_[static_cast<std::size_t>(i)];
    return {spring_index_.data() + begin, spring_other_.data() + begin,
            spring_offsets_[static_cast<std::size_t>(i) + 1] - begin, begin};
  }
  /// Per-spring strain (l - l0) / l0 (size #springs; 0 where l0 == 0).
  void strains(PointsCRef x, Eigen::VectorXd& strain) const;

private:
  friend struct kernels::SystemAccess;
  // forces() (external = true) or spring_forces() (external = false) through the spring runs
  // tile by tile; if update is not null, update(ctx, begin, end) on disjoint vertex ranges that
  // cover all vertices, each once its forces are complete and x, v of it are read no more
  // (kernels::SystemAccess::forces_then).
  void run_forces(double t, PointsCRef x, PointsCRef v, PointsRef f, bool external,
                  void (*update)(void*, int, int), void* ctx) const;

  const Model* model_;
  ForceField field_;
  Eigen::VectorXd inv_mass_;
  std::vector<std::uint8_t> pinned_mask_;
  // Vertex-to-spring incidence in CSR form, built once by the constructor: the entries
  // [spring_offsets_[i], spring_offsets_[i+1]) of vertex i hold, in increasing spring order, the
  // index of each incident spring and its other vertex (so forces are gathered per vertex in a
  // fixed order: no races, the same sums for any thread count).
  std::vector<int> spring_offsets_, spring_index_, spring_other_;
  // Vertex-to-triangle incidence in CSR form (for the wind force), increasing triangle order.
  std::vector<int> triangle_offsets_, triangle_list_;
  // The springs as runs by vertex part (see cloth/kernels_runs.h), built once by the constructor.
  kernels::SpringPlan plan_;
};

}  // namespace animkit::cloth
