// Collisions of cloth vertices with static obstacles: ground plane, sphere, capsule, box and any
// triangle mesh (CGAL AABB tree, closest-point queries). A vertex closer than `thickness` to an
// obstacle (or inside it) is projected to the offset surface; the normal velocity into the obstacle
// is removed and the tangential velocity is reduced by Coulomb friction. Designed so that
// self-collision can be added as another Obstacle-like pass later.
#pragma once

#include <memory>
#include <vector>

#include "common/types.h"

namespace animkit::cloth {

/// A static obstacle. Implementations: PlaneObstacle, SphereObstacle, CapsuleObstacle, BoxObstacle,
/// MeshObstacle.
class Obstacle {
public:
  virtual ~Obstacle() = default;
  /// Signed distance from p to the obstacle surface (negative inside), and the outward unit normal
  /// at the closest surface point.
  virtual double signed_distance(const Vec3& p, Vec3& normal) const = 0;
};

/// Plane through `point` with outward unit `normal` (the ground is point (0,0,0), normal (0,0,1)).
std::unique_ptr<Obstacle> make_plane(const Vec3& point, const Vec3& normal);
std::unique_ptr<Obstacle> make_sphere(const Vec3& center, double radius);
/// Capsule: all points within `radius` of segment [a, b].
std::unique_ptr<Obstacle> make_capsule(const Vec3& a, const Vec3& b, double radius);
/// Axis-aligned box [lo, hi].
std::unique_ptr<Obstacle> make_box(const Vec3& lo, const Vec3& hi);
/// Closed or open triangle mesh (#V by 3 vertices, #F by 3 triangles). For a closed mesh the
/// inside is negative; for an open one the distance is unsigned minus nothing (a thin shell).
std::unique_ptr<Obstacle> make_mesh(const Points& vertices, const Triangles& triangles);

struct CollisionReport {
  int contacts = 0;                 ///< vertices projected in this pass
  double friction_dissipated = 0.0; ///< kinetic energy removed by friction and inelastic contact (J)
};

/// Which vertices a CollisionSet::resolve pass moved and where they were before it (for the
/// energy the projection puts in, Simulator). Sized by the first pass that fills it; each pass
/// clears only the entries of the previous pass's vertices, so it does not allocate once warm.
struct ContactLog {
  std::vector<std::uint8_t> moved;  ///< #V flags, 1 where the last pass moved the vertex
  std::vector<int> vertices;        ///< the vertices the last pass moved, increasing
  Points before;                    ///< #V by 3 positions before the pass (every row; none when
                                    ///< the set has no obstacles)
};

/// A set of obstacles with a common thickness (m) and Coulomb friction coefficient.
class CollisionSet {
public:
  double thickness = 0.0;
  double friction = 0.0;

  void add(std::unique_ptr<Obstacle> obstacle);
  bool empty() const { return obstacles_.empty(); }
  std::size_t size() const { return obstacles_.size(); }

  /// Projects every non-pinned vertex of x (#V by 3) out of every obstacle (to distance >= thickness)
  /// and corrects v (#V by 3): normal component into the obstacle removed, tangential component
  /// reduced by friction * |normal velocity change| (Coulomb), never reversed. mass (#V) is used for
  /// the energy bookkeeping; pinned (#V flags, or empty) vertices are left alone. Parallel over
  /// vertices.
  /// If log is not null, it records the vertices moved (their flags, their list and their
  /// positions before the pass; see ContactLog).
  CollisionReport resolve(PointsRef x, PointsRef v, const Eigen::VectorXd& mass,
                          const std::vector<std::uint8_t>& pinned, ContactLog* log = nullptr) const;

  /// Smallest signed distance minus thickness over all obstacles and non-pinned vertices
  /// (>= -tolerance means no vertex is inside).
  double min_clearance(PointsCRef x, const std::vector<std::uint8_t>& pinned) const;

private:
  std::vector<std::unique_ptr<Obstacle>> obstacles_;
};

}  // namespace animkit::cloth
