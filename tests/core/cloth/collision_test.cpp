// Tests of the obstacles and the collision pass: signed distances against closed forms built
// point by point, the mesh obstacle against the exact box and sphere, and resolve()'s guarantees
// (no vertex inside, inelastic contact, Coulomb friction that never reverses, pins untouched).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../common/error_messages.h"
#include "cloth/builders.h"
#include "cloth/collision.h"
#include "common/error.h"

namespace animkit::cloth {
namespace {

const std::string kMeshDir = std::string(ANIMKIT_DATA_DIR) + "/meshes/";

using test::expect_error;

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Vec3(g(rng), g(rng), g(rng)).normalized();
}

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

void expect_vec_near(const Vec3& a, const Vec3& b, double tol, const std::string& what = "") {
  EXPECT_LE((a - b).norm(), tol) << what << ": (" << a.transpose() << ") vs (" << b.transpose() << ")";
}

// Cube [lo, hi] as 12 outward (counter-clockwise seen from outside) triangles.
void cube_mesh(const Vec3& lo, const Vec3& hi, Points& v, Triangles& f) {
  v.resize(8, 3);
  for (int k = 0; k < 8; ++k) v.row(k) << ((k & 1) ? hi.x() : lo.x()), ((k & 2) ? hi.y() : lo.y()), ((k & 4) ? hi.z() : lo.z());
  f.resize(12, 3);
  f << 0, 2, 3, 0, 3, 1,  // z = lo
      4, 5, 7, 4, 7, 6,   // z = hi
      0, 1, 5, 0, 5, 4,   // y = lo
      2, 6, 7, 2, 7, 3,   // y = hi
      0, 4, 6, 0, 6, 2,   // x = lo
      1, 3, 7, 1, 7, 5;   // x = hi
}

// ---------------------------------------------------------------------------------------------
// Primitives

TEST(ClothCollisionPrimitives, PlaneIsTheSignedHeightAlongTheUnitNormal) {
  const Vec3 point(0.5, -1.0, 2.0);
  const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0;
  const auto plane = make_plane(point, 3.0 * n);  // normalized by make_plane
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Vec3 tangent = random_unit(rng).cross(n);
    const double h = uniform(rng, -2.0, 2.0);
    const Vec3 p = point + 5.0 * tangent + h * n;
    Vec3 normal;
    EXPECT_NEAR(plane->signed_distance(p, normal), h, 1e-13);
    expect_vec_near(normal, n, 1e-15);
  }
}

TEST(ClothCollisionPrimitives, SphereInsideAndOutside) {
  const Vec3 c(1.0, 2.0, -0.5);
  const auto sphere = make_sphere(c, 0.7);
  std::mt19937 rng(2);
  for (int k = 0; k < 200; ++k) {
    const Vec3 u = random_unit(rng);
    const double r = uniform(rng, 0.0, 2.0);
    Vec3 normal;
    EXPECT_NEAR(sphere->signed_distance(c + r * u, normal), r - 0.7, 1e-14);
    if (r > 1e-3) expect_vec_near(normal, u, 1e-12);
  }
  Vec3 normal;
  EXPECT_DOUBLE_EQ(sphere->signed_distance(c, normal), -0.7);
  EXPECT_NEAR(normal.norm(), 1.0, 1e-15);
}

TEST(ClothCollisionPrimitives, CapsuleCylinderAndCaps) {
  const Vec3 a(-1.0, 0.5, 0.0), b(1.0, 1.5, 2.0);
  const Vec3 axis = (b - a).normalized();
  const double radius = 0.3;
  const auto capsule = make_capsule(a, b, radius);
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    Vec3 normal;
    // Cylinder part: a + t (b - a) + s u, u perpendicular to the axis.
    const Vec3 u = random_unit(rng).cross(axis).normalized();
    const double t = uniform(rng, 0.0, 1.0), s = uniform(rng, 0.01, 1.0);
    EXPECT_NEAR(capsule->signed_distance(a + t * (b - a) + s * u, normal), s - radius, 1e-13);
    expect_vec_near(normal, u, 1e-12, "cylinder normal");
    // Caps: b + s w with w . axis >= 0 (beyond b), a + s w with w . axis <= 0 (beyond a).
    Vec3 w = random_unit(rng);
    if (w.dot(axis) < 0.0) w = -w;
    EXPECT_NEAR(capsule->signed_distance(b + s * w, normal), s - radius, 1e-13);
    expect_vec_near(normal, w, 1e-12, "cap b normal");
    EXPECT_NEAR(capsule->signed_distance(a - s * w, normal), s - radius, 1e-13);
    expect_vec_near(normal, -w, 1e-12, "cap a normal");
  }
  Vec3 normal;
  EXPECT_NEAR(capsule->signed_distance(0.5 * (a + b), normal), -radius, 1e-15);
  EXPECT_NEAR(normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(normal.dot(axis), 0.0, 1e-15);
}

TEST(ClothCollisionPrimitives, BoxFacesEdgesCornersAndInside) {
  const Vec3 lo(-1.0, 0.0, 2.0), hi(0.5, 3.0, 2.5);
  const auto box = make_box(lo, hi);
  Vec3 normal;
  // Face region: beyond hi.x.
  EXPECT_NEAR(box->signed_distance(Vec3(0.9, 1.0, 2.2), normal), 0.4, 1e-15);
  expect_vec_near(normal, Vec3::UnitX(), 0.0);
  // Edge region: beyond lo.y and hi.z, x inside.
  EXPECT_NEAR(box->signed_distance(Vec3(0.0, -0.3, 2.9), normal), 0.5, 1e-15);
  expect_vec_near(normal, Vec3(0.0, -0.6, 0.8), 1e-15);
  // Corner regions: hi + s w, w > 0 componentwise, and lo - s w.
  std::mt19937 rng(4);
  for (int k = 0; k < 100; ++k) {
    const Vec3 w = random_unit(rng).cwiseAbs();
    const double s = uniform(rng, 0.01, 1.0);
    EXPECT_NEAR(box->signed_distance(hi + s * w, normal), s, 1e-14);
    expect_vec_near(normal, w, 1e-12);
    EXPECT_NEAR(box->signed_distance(lo - s * w, normal), s, 1e-14);
    expect_vec_near(normal, -w, 1e-12);
  }
  // Inside: minus the distance to the nearest face, that face's normal.
  EXPECT_NEAR(box->signed_distance(Vec3(0.0, 1.0, 2.3), normal), -0.2, 1e-15);  // nearest z = 2.5
  expect_vec_near(normal, Vec3::UnitZ(), 0.0);
  EXPECT_NEAR(box->signed_distance(Vec3(-0.9, 1.0, 2.25), normal), -0.1, 1e-15);  // nearest x = -1
  expect_vec_near(normal, -Vec3::UnitX(), 0.0);
  EXPECT_NEAR(box->signed_distance(Vec3(0.0, 2.95, 2.25), normal), -0.05, 1e-15);  // nearest y = 3
  expect_vec_near(normal, Vec3::UnitY(), 0.0);
}

// Random points: the sign agrees with an inside test and p - d n lands on the surface.
TEST(ClothCollisionPrimitives, ClosestPointsLieOnTheSurface) {
  const Vec3 lo(-0.5, -0.5, -0.5), hi(0.5, 0.8, 0.2);
  const auto box = make_box(lo, hi);
  const Vec3 c(0.1, 0.2, 0.3);
  const auto sphere = make_sphere(c, 0.6);
  std::mt19937 rng(5);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p(uniform(rng, -1, 1), uniform(rng, -1, 1.3), uniform(rng, -1, 1));
    Vec3 n;
    const double d = box->signed_distance(p, n);
    const bool inside = (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
    EXPECT_EQ(d < 0.0, inside) << p.transpose();
    const Vec3 q = p - d * n;
    EXPECT_TRUE(((q.array() >= lo.array() - 1e-14) && (q.array() <= hi.array() + 1e-14)).all()) << p.transpose();
    EXPECT_LT(std::min((q - lo).cwiseAbs().minCoeff(), (q - hi).cwiseAbs().minCoeff()), 1e-14) << p.transpose();
    const double ds = sphere->signed_distance(p, n);
    EXPECT_EQ(ds < 0.0, (p - c).norm() < 0.6);
    EXPECT_NEAR((p - ds * n - c).norm(), 0.6, 1e-14);
  }
}

TEST(ClothCollisionPrimitives, BadParametersAreNamed) {
  expect_error([] { make_plane(Vec3::Zero(), Vec3::Zero()); }, {"make_plane", "normal"});
  expect_error([] { make_sphere(Vec3::Zero(), -1.0); }, {"make_sphere", "radius", "-1"});
  expect_error([] { make_sphere(Vec3(0, std::nan(""), 0), 1.0); }, {"make_sphere", "center"});
  expect_error([] { make_capsule(Vec3::Zero(), Vec3::UnitX(), 0.0); }, {"make_capsule", "radius"});
  expect_error([] { make_box(Vec3::Zero(), Vec3(1.0, 0.0, 1.0)); }, {"make_box", "lo.y"});
  Points v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  Triangles f(1, 3);
  f << 0, 1, 2;
  expect_error([&] { make_mesh(v, f); }, {"make_mesh", "triangle 0", "zero area"});
  f << 0, 1, 3;
  expect_error([&] { make_mesh(v, f); }, {"make_mesh", "triangle 0", "vertex 3"});
  expect_error([] { CollisionSet().add(nullptr); }, {"null"});
}

// ---------------------------------------------------------------------------------------------
// Mesh obstacle

// The 12-triangle cube agrees with the exact box everywhere, including points whose closest
// feature is an edge or a corner (where only the pseudo-normal gives the right sign). Flipping
// every triangle (an inside-out mesh) changes nothing.
TEST(ClothCollisionMesh, CubeMeshMatchesTheBoxPrimitive) {
  const Vec3 lo(-1.0, -0.5, 0.0), hi(1.0, 0.5, 0.75);
  const auto box = make_box(lo, hi);
  Points v;
  Triangles f;
  cube_mesh(lo, hi, v, f);
  const auto mesh = make_mesh(v, f);
  Triangles flipped = f;
  flipped.col(1).swap(flipped.col(2));
  const auto inside_out = make_mesh(v, flipped);
  std::mt19937 rng(6);
  for (int k = 0; k < 3000; ++k) {
    Vec3 p;
    if (k % 3 == 0) {
      p = Vec3(uniform(rng, -1.5, 1.5), uniform(rng, -1, 1), uniform(rng, -0.5, 1.25));
    } else {
      // Near an edge or corner, inside or out: a random cube vertex plus a small offset.
      p = v.row(static_cast<int>(rng() % 8)).transpose() + 0.05 * Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    }
    Vec3 nb, nm, ni;
    const double db = box->signed_distance(p, nb);
    const double dm = mesh->signed_distance(p, nm);
    const double di = inside_out->signed_distance(p, ni);
    EXPECT_NEAR(dm, db, 1e-12) << p.transpose();
    EXPECT_NEAR(di, db, 1e-12) << p.transpose();
    // Inside with ties between faces the normals may differ; outside they must agree.
    if (db > 1e-9) {
      expect_vec_near(nm, nb, 1e-9, "mesh normal");
      expect_vec_near(ni, nb, 1e-9, "inside-out mesh normal");
    } else {
      EXPECT_NEAR(nm.norm(), 1.0, 1e-12);
    }
  }
}

// The regular tetrahedron's faces meet at 109.5 degrees between normals, so outside a sharp edge
// or corner the normal of a single incident face can point away from p: only the pseudo-normal
// signs those points right. References: the convex solid is the intersection of its face
// half-spaces; inside, the distance is the smallest face-plane distance; outside it lies between
// the largest plane distance and the distance to the nearest corner.
TEST(ClothCollisionMesh, TetrahedronIsSignedRightAtSharpEdgesAndCorners) {
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "tetrahedron.off", v, f);
  const auto mesh = make_mesh(v, f);
  std::vector<Vec3> normal(4);
  std::vector<double> offset(4);  // plane: normal . x = offset
  for (int t = 0; t < 4; ++t) {
    const Vec3 a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    normal[t] = (b - a).cross(c - a).normalized();
    offset[t] = normal[t].dot(a);
  }
  std::mt19937 rng(10);
  int outside_near_features = 0;
  for (int k = 0; k < 4000; ++k) {
    Vec3 p;
    if (k % 2 == 0) {
      p = Vec3(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
    } else {  // near a corner or an edge midpoint
      const int i = static_cast<int>(rng() % 4), j = static_cast<int>(rng() % 4);
      p = 0.5 * (v.row(i) + v.row(j)).transpose() + 0.3 * random_unit(rng);
    }
    double largest = -std::numeric_limits<double>::infinity();
    int nearest_face = 0;
    for (int t = 0; t < 4; ++t) {
      const double h = normal[t].dot(p) - offset[t];
      if (h > largest) {
        largest = h;
        nearest_face = t;
      }
    }
    Vec3 n;
    const double d = mesh->signed_distance(p, n);
    if (largest < 0.0) {
      EXPECT_NEAR(d, largest, 1e-12) << p.transpose();
      if (largest < -1e-9) {
        // Away from ties between faces the outward normal is the nearest face's.
        double second = -std::numeric_limits<double>::infinity();
        for (int t = 0; t < 4; ++t)
          if (t != nearest_face) second = std::max(second, normal[t].dot(p) - offset[t]);
        if (largest - second > 1e-9) expect_vec_near(n, normal[nearest_face], 1e-9, "inside normal");
      }
    } else {
      const double corner = (v.rowwise() - p.transpose()).rowwise().norm().minCoeff();
      EXPECT_GE(d, largest - 1e-12) << p.transpose();
      EXPECT_LE(d, corner + 1e-12) << p.transpose();
      EXPECT_GT(d, 0.0) << p.transpose();
      // Closest point p - d n is on the surface.
      const Vec3 q = p - d * n;
      double on = -std::numeric_limits<double>::infinity();
      for (int t = 0; t < 4; ++t) on = std::max(on, normal[t].dot(q) - offset[t]);
      EXPECT_NEAR(on, 0.0, 1e-12) << p.transpose();
      if (largest < d - 1e-6) ++outside_near_features;  // closest feature is an edge or corner
    }
  }
  EXPECT_GT(outside_near_features, 500);
}

// The closed icosphere (two subdivisions of the icosahedron, vertices on the unit sphere) agrees
// with the sphere primitive within the faceting error h = 1 - min_t sqrt(1 - R_t^2), R_t the
// circumradius of triangle t (the faceted surface lies between radii 1 - h and 1, so the two
// signed distances differ by at most h), plus the single-precision rounding of the file's
// coordinates by OpenMesh's reader (|v| - 1 within 1e-7).
TEST(ClothCollisionMesh, IcosphereAgreesWithTheSphereWithinTheFacetingError) {
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "icosphere2.ply", v, f);
  double h = 0.0;
  for (int t = 0; t < f.rows(); ++t) {
    const Vec3 a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
    const double circumradius = ab * bc * ca / (2.0 * (b - a).cross(c - a).norm());
    h = std::max(h, 1.0 - std::sqrt(1.0 - circumradius * circumradius));
  }
  ASSERT_GT(h, 0.01);  // the test must be able to tell facets from the sphere
  ASSERT_LT(h, 0.05);
  ASSERT_LT((v.rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-7);
  h += 2e-7;
  const auto mesh = make_mesh(v, f);
  const auto sphere = make_sphere(Vec3::Zero(), 1.0);
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p = uniform(rng, 0.0, 2.0) * random_unit(rng);
    Vec3 nm, ns;
    const double dm = mesh->signed_distance(p, nm);
    const double ds = sphere->signed_distance(p, ns);
    worst = std::max(worst, std::abs(dm - ds));
    EXPECT_LE(std::abs(dm - ds), h) << p.transpose();
    if (std::abs(ds) > h) {
      EXPECT_EQ(dm < 0.0, ds < 0.0) << p.transpose();
    }
    if (std::abs(ds) > 0.2 && p.norm() > 0.3) {
      EXPECT_GT(nm.dot(ns), 0.95) << p.transpose();
    }
  }
  EXPECT_GT(worst, 0.2 * h);  // the faceting shows
}

TEST(ClothCollisionMesh, OpenMeshIsAThinShell) {
  Points v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  const auto sheet = make_mesh(v, f);
  Vec3 n;
  EXPECT_NEAR(sheet->signed_distance(Vec3(0.3, 0.6, 0.25), n), 0.25, 1e-15);
  expect_vec_near(n, Vec3::UnitZ(), 1e-15);
  EXPECT_NEAR(sheet->signed_distance(Vec3(0.3, 0.6, -0.25), n), 0.25, 1e-15);
  expect_vec_near(n, -Vec3::UnitZ(), 1e-15);
  EXPECT_NEAR(sheet->signed_distance(Vec3(1.3, 1.4, 0.0), n), 0.5, 1e-15);  // corner (1, 1, 0)
  expect_vec_near(n, Vec3(0.6, 0.8, 0.0), 1e-15);
  EXPECT_NEAR(sheet->signed_distance(Vec3(0.5, 0.5, 0.0), n), 0.0, 1e-15);
  EXPECT_NEAR(n.norm(), 1.0, 1e-15);
}

TEST(ClothCollisionMesh, InconsistentlyOrientedClosedMeshIsRejected) {
  Points v;
  Triangles f;
  cube_mesh(Vec3::Zero(), Vec3::Ones(), v, f);
  std::swap(f(5, 1), f(5, 2));
  expect_error([&] { make_mesh(v, f); }, {"make_mesh", "same direction", "triangles"});
}

// ---------------------------------------------------------------------------------------------
// resolve() and min_clearance()

CollisionSet scene(double thickness, double friction) {
  CollisionSet set;
  set.thickness = thickness;
  set.friction = friction;
  set.add(make_plane(Vec3::Zero(), Vec3::UnitZ()));
  set.add(make_sphere(Vec3(-1.0, -1.0, 1.0), 0.5));
  set.add(make_capsule(Vec3(1.0, -1.5, 1.0), Vec3(1.0, -0.5, 1.2), 0.3));
  set.add(make_box(Vec3(-1.5, 0.5, 0.5), Vec3(-0.5, 1.5, 1.5)));
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "icosphere2.ply", v, f);
  v = v * 0.5;
  v.rowwise() += Eigen::RowVector3d(1.0, 1.0, 1.0);
  set.add(make_mesh(v, f));
  return set;
}

TEST(ClothCollisionResolve, NoVertexEndsInsideAnyObstacle) {
  const CollisionSet set = scene(0.02, 0.3);
  ASSERT_EQ(set.size(), 5u);
  std::mt19937 rng(8);
  const int n = 4000;
  Points x(n, 3), v(n, 3);
  for (int i = 0; i < n; ++i) {
    x.row(i) << uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -0.3, 2);
    v.row(i) = 3.0 * random_unit(rng).transpose();
  }
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 0.01);
  ASSERT_LT(set.min_clearance(x, {}), -0.2);
  const Points x_before = x, v_before = v;
  const CollisionReport report = set.resolve(x, v, mass, {});
  EXPECT_GE(set.min_clearance(x, {}), -1e-12);
  int moved = 0;
  double energy = 0.0;
  for (int i = 0; i < n; ++i) {
    if (x.row(i) != x_before.row(i)) ++moved;
    else EXPECT_EQ(v.row(i), v_before.row(i)) << i;  // untouched vertices keep their velocity
    EXPECT_LE(v.row(i).norm(), v_before.row(i).norm() + 1e-14) << i;
    energy += 0.5 * mass[i] * (v_before.row(i).squaredNorm() - v.row(i).squaredNorm());
  }
  EXPECT_GT(moved, n / 10);
  EXPECT_EQ(report.contacts, moved);
  EXPECT_NEAR(report.friction_dissipated, energy, 1e-12);
  EXPECT_GT(report.friction_dissipated, 0.0);
}

// Vertices are independent: positions and velocities do not depend on the thread count.
TEST(ClothCollisionResolve, SameResultOnOneAndTwoThreads) {
  const CollisionSet set = scene(0.01, 0.4);
  std::mt19937 rng(11);
  const int n = 3000;
  Points x(n, 3), v(n, 3);
  for (int i = 0; i < n; ++i) {
    x.row(i) << uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -0.3, 2);
    v.row(i) = random_unit(rng).transpose();
  }
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(n, 0.02);
  Points x1 = x, v1 = v, x2 = x, v2 = v;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const CollisionReport r1 = set.resolve(x1, v1, mass, {});
  omp_set_num_threads(2);
  const CollisionReport r2 = set.resolve(x2, v2, mass, {});
  omp_set_num_threads(threads);
  EXPECT_EQ(x1, x2);
  EXPECT_EQ(v1, v2);
  EXPECT_EQ(r1.contacts, r2.contacts);
  EXPECT_NEAR(r1.friction_dissipated, r2.friction_dissipated, 1e-12 * r1.friction_dissipated);
}

TEST(ClothCollisionResolve, InelasticContactAndCoulombFrictionOnTheGround) {
  Points x(1, 3), v(1, 3);
  const Eigen::VectorXd mass = Eigen::VectorXd::Constant(1, 2.0);
  for (double friction : {0.0, 0.2, 0.45, 10.0}) {
    CollisionSet set;
    set.thickness = 0.01;
    set.friction = friction;
    set.add(make_plane(Vec3::Zero(), Vec3::UnitZ()));
    x << 0.3, 0.4, -0.1;
    v << 1.2, -0.9, -2.0;  // |v_t| = 1.5, |v_n| = 2
    const CollisionReport r = set.resolve(x, v, mass, {});
    EXPECT_EQ(r.contacts, 1);
    EXPECT_EQ(x.row(0), Eigen::RowVector3d(0.3, 0.4, 0.01));
    EXPECT_EQ(v(0, 2), 0.0);
    const double factor = std::max(0.0, 1.0 - friction * 2.0 / 1.5);  // closed form
    EXPECT_NEAR(v(0, 0), 1.2 * factor, 1e-15) << friction;
    EXPECT_NEAR(v(0, 1), -0.9 * factor, 1e-15) << friction;
    if (friction == 0.0) {
      EXPECT_EQ(v(0, 0), 1.2);
      EXPECT_EQ(v(0, 1), -0.9);
    }
    const double kept = 1.5 * 1.5 * factor * factor;
    EXPECT_NEAR(r.friction_dissipated, 0.5 * 2.0 * (1.2 * 1.2 + 0.9 * 0.9 + 4.0 - kept), 1e-13);
  }
  // Moving out of the obstacle: projected, velocity kept, nothing dissipated.
  CollisionSet set;
  set.friction = 1.0;
  set.add(make_plane(Vec3::Zero(), Vec3::UnitZ()));
  x << 0.0, 0.0, -0.2;
  v << 1.0, 0.0, 0.5;
  const CollisionReport r = set.resolve(x, v, mass, {});
  EXPECT_EQ(x(0, 2), 0.0);
  EXPECT_EQ(v.row(0), Eigen::RowVector3d(1.0, 0.0, 0.5));
  EXPECT_EQ(r.friction_dissipated, 0.0);
}

// On curved obstacles: friction only scales the tangential velocity by a factor in [0, 1], by
// exactly max(0, 1 - mu |v_n| / |v_t|).
TEST(ClothCollisionResolve, FrictionNeverReversesTangentialVelocity) {
  std::mt19937 rng(9);
  const Vec3 c(0.0, 0.0, 0.0);
  for (double friction : {0.0, 0.5, 100.0}) {
    CollisionSet set;
    set.friction = friction;
    set.add(make_sphere(c, 1.0));
    const int n = 500;
    Points x(n, 3), v(n, 3);
    for (int i = 0; i < n; ++i) {
      x.row(i) = uniform(rng, 0.2, 0.99) * random_unit(rng).transpose();
      v.row(i) = uniform(rng, 0.1, 3.0) * random_unit(rng).transpose();
    }
    const Points x0 = x, v0 = v;
    set.resolve(x, v, Eigen::VectorXd::Ones(n), {});
    for (int i = 0; i < n; ++i) {
      const Vec3 normal = x.row(i).transpose().normalized();
      EXPECT_NEAR(x.row(i).norm(), 1.0, 1e-15);
      expect_vec_near(normal, x0.row(i).transpose().normalized(), 1e-14, "projected radially");
      const Vec3 before = v0.row(i).transpose(), after = v.row(i).transpose();
      const double vn = before.dot(normal);
      const Vec3 vt = before - vn * normal;
      if (vn >= 0.0) {
        EXPECT_EQ(after, before) << i;
        continue;
      }
      EXPECT_NEAR(after.dot(normal), 0.0, 1e-14) << i;
      const double expected = std::max(0.0, 1.0 - friction * (-vn) / vt.norm());
      expect_vec_near(after, expected * vt, 1e-13, "tangential velocity");
      EXPECT_GE(after.dot(vt), -1e-14) << "reversed at " << i;
      if (friction == 0.0) expect_vec_near(after, vt, 1e-14, "frictionless");
      if (friction == 100.0 && vt.norm() < 100.0 * (-vn)) {
        EXPECT_LT(after.norm(), 1e-14);
      }
    }
  }
}

TEST(ClothCollisionResolve, PinnedVerticesAreLeftAlone) {
  CollisionSet set;
  set.thickness = 0.05;
  set.add(make_plane(Vec3::Zero(), Vec3::UnitZ()));
  Points x(3, 3), v(3, 3);
  x << 0, 0, -1, 1, 0, -1, 2, 0, 1;
  v << 0, 0, -1, 0, 0, -1, 0, 0, -1;
  const std::vector<std::uint8_t> pinned{1, 0, 0};
  EXPECT_NEAR(set.min_clearance(x, pinned), -1.05, 1e-15);
  const CollisionReport r = set.resolve(x, v, Eigen::VectorXd::Ones(3), pinned);
  EXPECT_EQ(r.contacts, 1);
  EXPECT_EQ(x.row(0), Eigen::RowVector3d(0, 0, -1));
  EXPECT_EQ(v.row(0), Eigen::RowVector3d(0, 0, -1));
  EXPECT_NEAR(x(1, 2), 0.05, 1e-16);
  EXPECT_EQ(x(1, 0), 1.0);
  EXPECT_EQ(x(1, 1), 0.0);
  EXPECT_EQ(v.row(1), Eigen::RowVector3d(0, 0, 0));
  EXPECT_EQ(x.row(2), Eigen::RowVector3d(2, 0, 1));  // far away: untouched
  EXPECT_NEAR(set.min_clearance(x, pinned), 0.0, 1e-15);
  EXPECT_NEAR(set.min_clearance(x, {}), -1.05, 1e-15);
}

TEST(ClothCollisionResolve, GridDrapedOverASphereComesOut) {
  GridSpec spec;
  spec.nx = 30;
  spec.ny = 30;
  spec.width = 2.0;
  spec.height = 2.0;
  spec.pins = GridPins::TopEdge;
  const Model m = make_grid(spec);
  const Eigen::RowVector3d shift(1.0, 1.0, 0.1);
  Points x = m.x0.rowwise() - shift;  // centred, 0.1 below z = 0; the pinned top edge is at y = 1
  Points v = Points::Zero(x.rows(), 3);
  v.col(2).setConstant(-1.0);
  CollisionSet set;
  set.thickness = 0.01;
  set.friction = 0.5;
  set.add(make_sphere(Vec3::Zero(), 1.2));  // holds the middle of the pinned edge
  const auto mask = m.pinned_mask();
  std::vector<std::uint8_t> only_pins(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) only_pins[i] = !mask[i];
  ASSERT_LT(set.min_clearance(x, only_pins), -0.1);
  const CollisionReport r = set.resolve(x, v, m.mass, mask);
  EXPECT_GT(r.contacts, m.num_vertices() / 4);
  EXPECT_GE(set.min_clearance(x, mask), -1e-12);
  for (int p : m.pinned) {
    EXPECT_EQ(x.row(p), m.x0.row(p) - shift) << p;
    EXPECT_EQ(v(p, 2), -1.0) << p;
  }
  EXPECT_LT(set.min_clearance(x, only_pins), -0.1);  // pinned vertices still inside
}

TEST(ClothCollisionResolve, BadArgumentsAreNamed) {
  CollisionSet set;
  set.add(make_plane(Vec3::Zero(), Vec3::UnitZ()));
  Points x = Points::Zero(2, 3), v = Points::Zero(2, 3), w = Points::Zero(3, 3);
  expect_error([&] { set.resolve(x, w, Eigen::VectorXd::Ones(2), {}); }, {"v has 3 rows"});
  expect_error([&] { set.resolve(x, v, Eigen::VectorXd::Ones(1), {}); }, {"mass has 1"});
  expect_error([&] { set.resolve(x, v, Eigen::VectorXd::Ones(2), {0, 0, 0}); }, {"pinned has 3"});
  set.thickness = -0.1;
  expect_error([&] { set.resolve(x, v, Eigen::VectorXd::Ones(2), {}); }, {"thickness", "-0.1"});
  set.thickness = 0.0;
  set.friction = std::nan("");
  expect_error([&] { set.resolve(x, v, Eigen::VectorXd::Ones(2), {}); }, {"friction"});
  EXPECT_EQ(CollisionSet().min_clearance(x, {}), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace animkit::cloth
