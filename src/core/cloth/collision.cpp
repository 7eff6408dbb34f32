// Static obstacles (plane, sphere, capsule, box, triangle mesh) and the collision pass that keeps
// cloth vertices outside them, with inelastic contact and Coulomb friction.
#include "cloth/collision.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cloth/triangle_checks.h"
#include "common/error.h"

namespace animkit::cloth {

namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

/// Some unit vector perpendicular to the unit or non-unit vector `axis` (non-zero).
Vec3 any_perpendicular(const Vec3& axis) {
  const Vec3 helper = std::abs(axis.x()) < 0.9 * axis.norm() ? Vec3::UnitX() : Vec3::UnitY();
  return axis.cross(helper).normalized();
}

/// Half-space n . (p - point) <= 0, n the outward unit normal.
class PlaneObstacle final : public Obstacle {
public:
  PlaneObstacle(const Vec3& point, const Vec3& normal) : point_(point), normal_(normal.normalized()) {}
  double signed_distance(const Vec3& p, Vec3& normal) const override {
    normal = normal_;
    return normal_.dot(p - point_);
  }

private:
  Vec3 point_, normal_;
};

/// Ball |p - c| <= r: distance |p - c| - r, normal (p - c) / |p - c| (+z at the centre).
class SphereObstacle final : public Obstacle {
public:
  SphereObstacle(const Vec3& center, double radius) : center_(center), radius_(radius) {}
  double signed_distance(const Vec3& p, Vec3& normal) const override {
    const Vec3 r = p - center_;
    const double length = r.norm();
    normal = length > 0.0 ? Vec3(r / length) : Vec3::UnitZ();
    return length - radius_;
  }

private:
  Vec3 center_;
  double radius_;
};

/// Points within r of segment [a, b]: distance |p - q| - r with q the closest point of the segment,
/// q = a + clamp((p - a).(b - a) / |b - a|^2, 0, 1) (b - a); normal (p - q) / |p - q| (on the axis
/// some direction perpendicular to it).
class CapsuleObstacle final : public Obstacle {
public:
  CapsuleObstacle(const Vec3& a, const Vec3& b, double radius)
      : a_(a), ab_(b - a), length2_((b - a).squaredNorm()), radius_(radius),
        fallback_(length2_ > 0.0 ? any_perpendicular(b - a) : Vec3::UnitZ()) {}
  double signed_distance(const Vec3& p, Vec3& normal) const override {
    const double t = length2_ > 0.0 ? std::clamp((p - a_).dot(ab_) / length2_, 0.0, 1.0) : 0.0;
    const Vec3 r = p - (a_ + t * ab_);
    const double length = r.norm();
    normal = length > 0.0 ? Vec3(r / length) : fallback_;
    return length - radius_;
  }

private:
  Vec3 a_, ab_;
  double length2_, radius_;
  Vec3 fallback_;
};

/// Axis-aligned box [lo, hi]. Outside: distance to the clamped point q = min(max(p, lo), hi),
/// normal (p - q) / |p - q|. Inside or on the surface: minus the distance to the nearest face,
/// normal that face's outward normal (the exact signed distance of a box).
class BoxObstacle final : public Obstacle {
public:
  BoxObstacle(const Vec3& lo, const Vec3& hi) : lo_(lo), hi_(hi) {}
  double signed_distance(const Vec3& p, Vec3& normal) const override {
    const Vec3 q = p.cwiseMax(lo_).cwiseMin(hi_);
    const Vec3 r = p - q;
    const double length = r.norm();
    if (length > 0.0) {
      normal = r / length;
      return length;
    }
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const double to_lo = p[k] - lo_[k], to_hi = hi_[k] - p[k];
      if (to_lo < nearest) {
        nearest = to_lo;
        normal = -Vec3::Unit(k);
      }
      if (to_hi < nearest) {
        nearest = to_hi;
        normal = Vec3::Unit(k);
      }
    }
    return -nearest;
  }

private:
  Vec3 lo_, hi_;
};

/// Feature of a triangle that holds the closest point: its interior, edge k (corners k, k+1) or
/// corner k.
enum class Feature { Face, Edge, Vertex };

struct ClosestOnTriangle {
  Vec3 point;
  Feature feature;
  int index;  ///< edge or corner index (0..2); unused for Face
};

/// Closest point of triangle (a, b, c) to p and the feature that holds it (Ericson, "Real-Time
/// Collision Detection", 2005, section 5.1.5, by Voronoi regions).
ClosestOnTriangle closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::Vertex, 0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::Vertex, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, Feature::Edge, 0};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::Vertex, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, Feature::Edge, 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Feature::Edge, 1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::Face, 0};
}

/// Static triangle mesh. Closest points come from a CGAL AABB tree (Simple_cartesian<double>,
/// AABB_triangle_primitive); the closest feature of the winning triangle is recomputed by Voronoi
/// regions. A closed mesh (every edge in exactly two triangles, traversed in opposite directions)
/// is signed by the angle-weighted pseudo-normal of that feature (Baerentzen and Aanaes, "Signed
/// distance computation using the angle weighted pseudonormal", IEEE TVCG 11(3), 2005): the face
/// normal, the sum of the two face normals at an edge, or the incident-angle-weighted sum of face
/// normals at a vertex; p is inside where (p - closest) . pseudo-normal < 0. An inside-out closed
/// mesh (negative enclosed volume) is flipped. Any other mesh is a thin shell: the distance is
/// unsigned and the normal points from the closest point towards p.
class MeshObstacle final : public Obstacle {
public:
  MeshObstacle(const Points& vertices, const Triangles& triangles);
  MeshObstacle(const MeshObstacle&) = delete;
  MeshObstacle& operator=(const MeshObstacle&) = delete;
  double signed_distance(const Vec3& p, Vec3& normal) const override;

private:
  using Kernel = CGAL::Simple_cartesian<double>;
  using Triangle3 = Kernel::Triangle_3;
  using Iterator = std::vector<Triangle3>::const_iterator;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

  Points vertices_;
  Triangles triangles_;
  std::vector<Triangle3> cgal_triangles_;  // the tree points into this; never resized after build
  Tree tree_;
  bool closed_ = false;
  std::vector<Vec3> face_normal_;    // #F unit normals
  std::vector<Vec3> edge_normal_;    // 3 #F: pseudo-normal of edge k of triangle t at 3 t + k
  std::vector<Vec3> vertex_normal_;  // #V angle-weighted pseudo-normals
  double tiny_ = 0.0;                // distances below this use the pseudo-normal as the normal
};

MeshObstacle::MeshObstacle(const Points& vertices, const Triangles& triangles)
    : vertices_(vertices), triangles_(triangles) {
  const int nf = static_cast<int>(triangles.rows());
  cgal_triangles_.reserve(static_cast<std::size_t>(nf));
  auto point = [&](int v) { return Kernel::Point_3(vertices(v, 0), vertices(v, 1), vertices(v, 2)); };
  for (int t = 0; t < nf; ++t)
    cgal_triangles_.emplace_back(point(triangles(t, 0)), point(triangles(t, 1)), point(triangles(t, 2)));
  tree_.insert(cgal_triangles_.cbegin(), cgal_triangles_.cend());
  tree_.build();
  tree_.accelerate_distance_queries();  // built now, so that concurrent queries only read
  tiny_ = 1e-12 * (vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).norm();

  // Half-edges sorted by undirected edge: closed iff each edge has two, in opposite directions.
  std::vector<std::array<int, 4>> half;  // (min vertex, max vertex, 3 t + k, direction)
  half.reserve(3 * static_cast<std::size_t>(nf));
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      half.push_back({std::min(a, b), std::max(a, b), 3 * t + k, a < b ? 1 : 0});
    }
  std::sort(half.begin(), half.end());
  closed_ = true;
  for (std::size_t i = 0; closed_ && i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j][0] == half[i][0] && half[j][1] == half[i][1]) ++j;
    closed_ = j - i == 2;
    i = j;
  }
  if (closed_)
    for (std::size_t i = 0; i < half.size(); i += 2)
      require(half[i][3] != half[i + 1][3], "make_mesh: triangles ", half[i][2] / 3, " and ", half[i + 1][2] / 3,
              " traverse edge (", half[i][0], ", ", half[i][1],
              ") in the same direction: orient the closed mesh consistently");
  if (!closed_) {
    face_normal_.resize(static_cast<std::size_t>(nf));
    for (int t = 0; t < nf; ++t) {
      const Vec3 a = vertices.row(triangles(t, 0)), b = vertices.row(triangles(t, 1)), c = vertices.row(triangles(t, 2));
      face_normal_[static_cast<std::size_t>(t)] = (b - a).cross(c - a).normalized();
    }
    return;
  }

  double volume6 = 0.0;  // six times the enclosed volume (divergence theorem)
  for (int t = 0; t < nf; ++t) {
    const Vec3 a = vertices.row(triangles(t, 0)), b = vertices.row(triangles(t, 1)), c = vertices.row(triangles(t, 2));
    volume6 += a.dot(b.cross(c));
  }
  const double orientation = volume6 < 0.0 ? -1.0 : 1.0;

  face_normal_.resize(static_cast<std::size_t>(nf));
  vertex_normal_.assign(static_cast<std::size_t>(vertices.rows()), Vec3::Zero());
  for (int t = 0; t < nf; ++t) {
    const Vec3 a = vertices.row(triangles(t, 0)), b = vertices.row(triangles(t, 1)), c = vertices.row(triangles(t, 2));
    const Vec3 n = orientation * (b - a).cross(c - a).normalized();
    face_normal_[static_cast<std::size_t>(t)] = n;
    const std::array<Vec3, 3> corner{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = corner[static_cast<std::size_t>((k + 1) % 3)] - corner[static_cast<std::size_t>(k)];
      const Vec3 w = corner[static_cast<std::size_t>((k + 2) % 3)] - corner[static_cast<std::size_t>(k)];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w));
      vertex_normal_[static_cast<std::size_t>(triangles(t, k))] += angle * n;
    }
  }
  edge_normal_.resize(3 * static_cast<std::size_t>(nf));
  for (std::size_t i = 0; i < half.size(); i += 2) {
    const int h0 = half[i][2], h1 = half[i + 1][2];
    const Vec3 sum = face_normal_[static_cast<std::size_t>(h0 / 3)] + face_normal_[static_cast<std::size_t>(h1 / 3)];
    edge_normal_[static_cast<std::size_t>(h0)] = sum;
    edge_normal_[static_cast<std::size_t>(h1)] = sum;
  }
}

double MeshObstacle::signed_distance(const Vec3& p, Vec3& normal) const {
  const auto hit = tree_.closest_point_and_primitive(Kernel::Point_3(p.x(), p.y(), p.z()));
  const int t = static_cast<int>(hit.second - cgal_triangles_.cbegin());
  const ClosestOnTriangle closest =
      closest_on_triangle(p, vertices_.row(triangles_(t, 0)), vertices_.row(triangles_(t, 1)),
                          vertices_.row(triangles_(t, 2)));
  const Vec3 r = p - closest.point;
  const double distance = r.norm();
  const Vec3& face = face_normal_[static_cast<std::size_t>(t)];
  if (!closed_) {
    normal = distance > tiny_ ? Vec3(r / distance) : face;
    return distance;
  }
  Vec3 pseudo = face;
  if (closest.feature == Feature::Edge)
    pseudo = edge_normal_[3 * static_cast<std::size_t>(t) + static_cast<std::size_t>(closest.index)];
  else if (closest.feature == Feature::Vertex)
    pseudo = vertex_normal_[static_cast<std::size_t>(triangles_(t, closest.index))];
  const double sign = r.dot(pseudo) < 0.0 ? -1.0 : 1.0;
  if (distance > tiny_) {
    normal = (sign / distance) * r;
  } else {
    const double length = pseudo.norm();
    normal = length > 0.0 ? Vec3(pseudo / length) : face;
  }
  return sign * distance;
}

constexpr int kMaxPasses = 8;  // passes over all obstacles per vertex (obstacles may push back)

}  // namespace

std::unique_ptr<Obstacle> make_plane(const Vec3& point, const Vec3& normal) {
  require(finite(point), "make_plane: point has a non-finite coordinate: (", point.transpose(), ")");
  require(finite(normal) && normal.norm() > 0.0, "make_plane: normal must be finite and non-zero, got (",
          normal.transpose(), ")");
  return std::make_unique<PlaneObstacle>(point, normal);
}

std::unique_ptr<Obstacle> make_sphere(const Vec3& center, double radius) {
  require(finite(center), "make_sphere: center has a non-finite coordinate: (", center.transpose(), ")");
  require(std::isfinite(radius) && radius > 0.0, "make_sphere: radius must be finite and > 0, got ", radius);
  return std::make_unique<SphereObstacle>(center, radius);
}

std::unique_ptr<Obstacle> make_capsule(const Vec3& a, const Vec3& b, double radius) {
  require(finite(a), "make_capsule: end a has a non-finite coordinate: (", a.transpose(), ")");
  require(finite(b), "make_capsule: end b has a non-finite coordinate: (", b.transpose(), ")");
  require(std::isfinite(radius) && radius > 0.0, "make_capsule: radius must be finite and > 0, got ", radius);
  return std::make_unique<CapsuleObstacle>(a, b, radius);
}

std::unique_ptr<Obstacle> make_box(const Vec3& lo, const Vec3& hi) {
  require(finite(lo), "make_box: lo has a non-finite coordinate: (", lo.transpose(), ")");
  require(finite(hi), "make_box: hi has a non-finite coordinate: (", hi.transpose(), ")");
  for (int k = 0; k < 3; ++k)
    require(lo[k] < hi[k], "make_box: lo.", "xyz"[k], " = ", lo[k], " must be < hi.", "xyz"[k], " = ", hi[k]);
  return std::make_unique<BoxObstacle>(lo, hi);
}

std::unique_ptr<Obstacle> make_mesh(const Points& vertices, const Triangles& triangles) {
  require(triangles.rows() > 0, "make_mesh: no triangles");
  detail::check_finite_vertices("make_mesh", vertices);
  detail::check_triangles("make_mesh", vertices, triangles);
  return std::make_unique<MeshObstacle>(vertices, triangles);
}

void CollisionSet::add(std::unique_ptr<Obstacle> obstacle) {
  require(obstacle != nullptr, "CollisionSet::add: obstacle is null");
  obstacles_.push_back(std::move(obstacle));
}

// Per vertex, up to kMaxPasses passes over the obstacles; in each, an obstacle at signed distance
// d < thickness moves the vertex by (thickness - d) n along its outward normal n and, if the
// normal velocity v_n = v . n is negative, sets v <- v - v_n n (inelastic contact) and then scales
// the tangential velocity v_t by max(0, 1 - friction |v_n| / |v_t|) (Coulomb: the tangential
// change is at most friction times the normal change, and never reverses v_t). The kinetic energy
// removed is sum_i m_i (|v_i,before|^2 - |v_i,after|^2) / 2. Vertices are independent, so the
// loop is parallel; only the two report sums are reductions (their summation order, and so their
// last bits, depend on the thread count; positions and velocities do not). With a ContactLog, each
// vertex copies its row into `before` and a moved one sets its own flag in the loop (no races),
// and one serial sweep over the flags after it lists them in increasing order (only when
// something moved).
CollisionReport CollisionSet::resolve(PointsRef x, PointsRef v, const Eigen::VectorXd& mass,
                                      const std::vector<std::uint8_t>& pinned, ContactLog* log) const {
  const Eigen::Index n = x.rows();
  require(v.rows() == n, "CollisionSet::resolve: v has ", v.rows(), " rows, x has ", n);
  require(mass.size() == n, "CollisionSet::resolve: mass has ", mass.size(), " entries, x has ", n, " rows");
  require(pinned.empty() || static_cast<Eigen::Index>(pinned.size()) == n, "CollisionSet::resolve: pinned has ",
          pinned.size(), " entries, x has ", n, " rows");
  require(std::isfinite(thickness) && thickness >= 0.0, "CollisionSet::resolve: thickness must be finite and >= 0, got ",
          thickness);
  require(std::isfinite(friction) && friction >= 0.0, "CollisionSet::resolve: friction must be finite and >= 0, got ",
          friction);
  CollisionReport report;
  std::uint8_t* moved_flags = nullptr;
  double* before[3] = {nullptr, nullptr, nullptr};
  if (log != nullptr) {
    if (static_cast<Eigen::Index>(log->moved.size()) != n || log->before.rows() != n) {
      log->moved.assign(static_cast<std::size_t>(n), 0);
      log->before.resize(n, 3);
      log->vertices.clear();
      log->vertices.reserve(static_cast<std::size_t>(n));
    }
    for (const int i : log->vertices) log->moved[static_cast<std::size_t>(i)] = 0;
    log->vertices.clear();
    moved_flags = log->moved.data();
    for (int d = 0; d < 3; ++d) before[d] = log->before.data() + d * log->before.outerStride();
  }
  if (obstacles_.empty()) return report;

  int contacts = 0;
  double dissipated = 0.0;
  const bool any_pinned = !pinned.empty();
#pragma omp parallel for schedule(static) reduction(+ : contacts, dissipated)
  for (Eigen::Index i = 0; i < n; ++i) {
    if (moved_flags != nullptr) {
      for (int d = 0; d < 3; ++d) before[d][i] = x(i, d);
    }
    if (any_pinned && pinned[static_cast<std::size_t>(i)]) continue;
    Vec3 p = x.row(i).transpose();
    Vec3 vel = v.row(i).transpose();
    const double speed2_before = vel.squaredNorm();
    bool touched = false;
    for (int pass = 0; pass < kMaxPasses; ++pass) {
      bool moved = false;
      for (const auto& obstacle : obstacles_) {
        Vec3 normal;
        const double d = obstacle->signed_distance(p, normal);
        if (!(d < thickness)) continue;
        p += (thickness - d) * normal;
        moved = true;
        const double vn = vel.dot(normal);
        if (vn < 0.0) {
          vel -= vn * normal;
          const double vt = vel.norm();
          const double cut = friction * (-vn);
          vel *= vt > cut ? 1.0 - cut / vt : 0.0;
        }
      }
      if (!moved) break;
      touched = true;
    }
    if (touched) {
      if (moved_flags != nullptr) moved_flags[i] = 1;
      x.row(i) = p.transpose();
      v.row(i) = vel.transpose();
      ++contacts;
      dissipated += 0.5 * mass[i] * (speed2_before - vel.squaredNorm());
    }
  }
  if (moved_flags != nullptr && contacts > 0) {
    for (Eigen::Index i = 0; i < n; ++i)
      if (moved_flags[i]) log->vertices.push_back(static_cast<int>(i));
  }
  report.contacts = contacts;
  report.friction_dissipated = dissipated;
  return report;
}

// +infinity when there are no obstacles or no non-pinned vertices.
double CollisionSet::min_clearance(PointsCRef x, const std::vector<std::uint8_t>& pinned) const {
  const Eigen::Index n = x.rows();
  require(pinned.empty() || static_cast<Eigen::Index>(pinned.size()) == n, "CollisionSet::min_clearance: pinned has ",
          pinned.size(), " entries, x has ", n, " rows");
  double clearance = std::numeric_limits<double>::infinity();
  const bool any_pinned = !pinned.empty();
#pragma omp parallel for schedule(static) reduction(min : clearance)
  for (Eigen::Index i = 0; i < n; ++i) {
    if (any_pinned && pinned[static_cast<std::size_t>(i)]) continue;
    const Vec3 p = x.row(i).transpose();
    for (const auto& obstacle : obstacles_) {
      Vec3 normal;
      clearance = std::min(clearance, obstacle->signed_distance(p, normal) - thickness);
    }
  }
  return clearance;
}

}  // namespace animkit::cloth
