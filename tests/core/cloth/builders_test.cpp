// Tests of the mass-spring builders: the lecture's grid, triangle meshes (and the mesh files in
// data/meshes), line networks. References are counted by hand or from closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <utility>

#include "../common/error_messages.h"
#include "cloth/builders.h"
#include "common/error.h"

namespace animkit::cloth {
namespace {

const std::string kMeshDir = std::string(ANIMKIT_DATA_DIR) + "/meshes/";

using test::expect_error;

int count_type(const Model& m, SpringType t) {
  return static_cast<int>(std::count(m.springs.type.begin(), m.springs.type.end(), t));
}

double spring_length(const Model& m, std::size_t s) {
  return (m.x0.row(m.springs.a[s]) - m.x0.row(m.springs.b[s])).norm();
}

Model two_triangle_square(double total_mass = 1.0) {
  Points v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  return make_from_mesh(v, f, SpringSet{}, total_mass);
}

// Six times the signed volume enclosed by a triangle mesh (positive when oriented outward).
double volume6(const Points& v, const Triangles& f) {
  double sum = 0.0;
  for (int t = 0; t < f.rows(); ++t)
    sum += Vec3(v.row(f(t, 0))).dot(Vec3(v.row(f(t, 1))).cross(Vec3(v.row(f(t, 2)))));
  return sum;
}

// ---------------------------------------------------------------------------------------------
// Grid

TEST(ClothGridBuilder, SpringCountsMatchTheLectureFormulas) {
  for (auto [nx, ny] : std::initializer_list<std::pair<int, int>>{{2, 2}, {3, 2}, {2, 5}, {5, 4}, {20, 20}, {7, 13}}) {
    GridSpec spec;
    spec.nx = nx;
    spec.ny = ny;
    const Model m = make_grid(spec);
    EXPECT_EQ(m.num_vertices(), nx * ny);
    EXPECT_EQ(count_type(m, SpringType::Structural), ny * (nx - 1) + nx * (ny - 1)) << nx << "x" << ny;
    EXPECT_EQ(count_type(m, SpringType::Shear), 2 * (nx - 1) * (ny - 1)) << nx << "x" << ny;
    EXPECT_EQ(count_type(m, SpringType::Bend), ny * (nx - 2) + nx * (ny - 2)) << nx << "x" << ny;
    EXPECT_EQ(m.triangles.rows(), 2 * (nx - 1) * (ny - 1));
  }
}

TEST(ClothGridBuilder, SpringsJoinTheLectureNeighboursOnce) {
  GridSpec spec;
  spec.nx = 6;
  spec.ny = 5;
  const Model m = make_grid(spec);
  std::set<std::pair<int, int>> seen;
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const int a = std::min(m.springs.a[s], m.springs.b[s]), b = std::max(m.springs.a[s], m.springs.b[s]);
    EXPECT_TRUE(seen.insert({a, b}).second) << "spring " << s << " duplicates (" << a << ", " << b << ")";
    const int di = b / spec.nx - a / spec.nx, dj = b % spec.nx - a % spec.nx;  // b comes later: di >= 0
    switch (m.springs.type[s]) {
      case SpringType::Structural:
        EXPECT_TRUE((di == 0 && dj == 1) || (di == 1 && dj == 0)) << s;
        break;
      case SpringType::Shear:
        EXPECT_TRUE(di == 1 && (dj == 1 || dj == -1)) << s;
        break;
      case SpringType::Bend:
        EXPECT_TRUE((di == 0 && dj == 2) || (di == 2 && dj == 0)) << s;
        break;
    }
  }
}

TEST(ClothGridBuilder, GeometryRestLengthsAndParameters) {
  GridSpec spec;
  spec.nx = 5;
  spec.ny = 4;
  spec.width = 2.0;   // dx = 0.5
  spec.height = 1.2;  // dy = 0.4
  spec.springs.structural = {500.0, 1.5};
  spec.springs.shear = {300.0, 0.5};
  spec.springs.bend = {20.0, 0.25};
  spec.springs.rest_length_scale = 0.9;
  const Model m = make_grid(spec);
  const double dx = 0.5, dy = 0.4, s = 0.9;
  for (int i = 0; i < spec.ny; ++i)
    for (int j = 0; j < spec.nx; ++j) {
      EXPECT_NEAR(m.x0(i * spec.nx + j, 0), j * dx, 1e-15);
      EXPECT_NEAR(m.x0(i * spec.nx + j, 1), i * dy, 1e-15);
      EXPECT_EQ(m.x0(i * spec.nx + j, 2), 0.0);
    }
  EXPECT_EQ(m.v0, Points::Zero(m.num_vertices(), 3));
  for (std::size_t k = 0; k < m.springs.size(); ++k) {
    const int da = m.springs.a[k], db = m.springs.b[k];
    const int di = std::abs(db / spec.nx - da / spec.nx), dj = std::abs(db % spec.nx - da % spec.nx);
    const double expected = s * std::hypot(dj * dx, di * dy);
    EXPECT_NEAR(m.springs.rest_length[k], expected, 1e-14) << k;
    const SpringParams& p = spec.springs[m.springs.type[k]];
    EXPECT_EQ(m.springs.ks[k], p.ks);
    EXPECT_EQ(m.springs.kd[k], p.kd);
  }
  EXPECT_EQ(spec.springs[SpringType::Shear].ks, 300.0);
  EXPECT_EQ(spec.springs[SpringType::Bend].kd, 0.25);
}

TEST(ClothGridBuilder, MassIsEvenAndSumsToTotal) {
  GridSpec spec;
  spec.nx = 7;
  spec.ny = 3;
  spec.total_mass = 2.1;
  const Model m = make_grid(spec);
  EXPECT_NEAR(m.mass.sum(), 2.1, 1e-14);
  EXPECT_DOUBLE_EQ(m.mass.minCoeff(), 0.1);
  EXPECT_DOUBLE_EQ(m.mass.maxCoeff(), 0.1);
}

TEST(ClothGridBuilder, PinsAndTriangles) {
  GridSpec spec;
  spec.nx = 4;
  spec.ny = 3;
  spec.width = 1.5;
  spec.height = 0.8;
  spec.pins = GridPins::TopCorners;
  Model m = make_grid(spec);
  ASSERT_EQ(m.pinned.size(), 2u);
  EXPECT_EQ(m.x0.row(m.pinned[0]), Eigen::RowVector3d(0.0, 0.8, 0.0));
  EXPECT_EQ(m.x0.row(m.pinned[1]), Eigen::RowVector3d(1.5, 0.8, 0.0));
  EXPECT_TRUE(m.pin_paths.empty());

  spec.pins = GridPins::TopEdge;
  m = make_grid(spec);
  ASSERT_EQ(m.pinned.size(), 4u);
  for (int p : m.pinned) EXPECT_EQ(m.x0(p, 1), 0.8) << p;
  EXPECT_TRUE(std::is_sorted(m.pinned.begin(), m.pinned.end()));

  spec.pins = GridPins::None;
  m = make_grid(spec);
  EXPECT_TRUE(m.pinned.empty());

  // Triangles tile the rectangle once, all counter-clockwise seen from +z.
  double area = 0.0;
  for (int t = 0; t < m.triangles.rows(); ++t) {
    const Vec3 a = m.x0.row(m.triangles(t, 0)), b = m.x0.row(m.triangles(t, 1)), c = m.x0.row(m.triangles(t, 2));
    const Vec3 n = (b - a).cross(c - a);
    EXPECT_GT(n.z(), 0.0) << t;
    area += 0.5 * n.z();
  }
  EXPECT_NEAR(area, 1.5 * 0.8, 1e-14);
}

TEST(ClothGridBuilder, BadInputNamesTheArgument) {
  GridSpec spec;
  spec.nx = 1;
  expect_error([&] { make_grid(spec); }, {"nx", "1"});
  spec = GridSpec{};
  spec.ny = 0;
  expect_error([&] { make_grid(spec); }, {"ny", "0"});
  spec = GridSpec{};
  spec.width = -1.0;
  expect_error([&] { make_grid(spec); }, {"width", "-1"});
  spec = GridSpec{};
  spec.height = std::nan("");
  expect_error([&] { make_grid(spec); }, {"height"});
  spec = GridSpec{};
  spec.total_mass = 0.0;
  expect_error([&] { make_grid(spec); }, {"total_mass"});
  spec = GridSpec{};
  spec.springs.rest_length_scale = 0.0;
  expect_error([&] { make_grid(spec); }, {"rest_length_scale"});
  spec = GridSpec{};
  spec.springs.shear.ks = std::nan("");
  expect_error([&] { make_grid(spec); }, {"ks"});
}

// ---------------------------------------------------------------------------------------------
// Triangle meshes

struct MeshCase {
  const char* file;
  int vertices, triangles, edges, interior_edges;
  bool closed;
};

TEST(ClothMeshBuilder, ReadsEachDataMeshWithKnownSpringCounts) {
  // Closed meshes: E = 3F/2 and every edge is interior (Euler: V - E + F = 2).
  const MeshCase cases[] = {
      {"tetrahedron.off", 4, 4, 6, 6, true},
      {"icosahedron.obj", 12, 20, 30, 30, true},
      {"icosphere2.ply", 162, 320, 480, 480, true},
      {"square_2x2.stl", 9, 8, 16, 8, false},
  };
  for (const MeshCase& c : cases) {
    SCOPED_TRACE(c.file);
    Points v;
    Triangles f;
    read_triangle_mesh(kMeshDir + c.file, v, f);
    ASSERT_EQ(v.rows(), c.vertices);
    ASSERT_EQ(f.rows(), c.triangles);
    if (c.closed) {
      EXPECT_GT(volume6(v, f), 0.0) << "data mesh oriented inward";
    }
    const Model m = make_from_mesh(v, f, SpringSet{}, 1.0);
    EXPECT_EQ(count_type(m, SpringType::Structural), c.edges);
    EXPECT_EQ(count_type(m, SpringType::Bend), c.interior_edges);
    EXPECT_EQ(count_type(m, SpringType::Shear), 0);
    EXPECT_NEAR(m.mass.sum(), 1.0, 1e-14);
    EXPECT_EQ(m.triangles, f);
  }
}

// OpenMesh's OBJ, PLY and STL readers parse coordinates in single precision.
TEST(ClothMeshBuilder, ReaderKeepsTheFileCoordinates) {
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "icosphere2.ply", v, f);
  EXPECT_LT((v.rowwise().norm().array() - 1.0).abs().maxCoeff(), 1e-7);
  EXPECT_EQ(f.row(0), Eigen::RowVector3i(0, 42, 44));  // first face written by generate.py
  read_triangle_mesh(kMeshDir + "icosahedron.obj", v, f);
  EXPECT_NEAR(v(0, 0), -0.5257311121191336, 1e-7);
  EXPECT_NEAR(v(0, 1), 0.85065080835204, 1e-7);
  EXPECT_EQ(f.row(19), Eigen::RowVector3i(9, 8, 1));
  read_triangle_mesh(kMeshDir + "tetrahedron.off", v, f);
  EXPECT_EQ(v.row(1), Eigen::RowVector3d(1, -1, -1));
  EXPECT_EQ(f.row(3), Eigen::RowVector3i(1, 3, 2));
}

TEST(ClothMeshBuilder, TwoTriangleSquare) {
  const Model m = two_triangle_square();
  EXPECT_EQ(count_type(m, SpringType::Structural), 5);
  ASSERT_EQ(count_type(m, SpringType::Bend), 1);
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    if (m.springs.type[s] != SpringType::Bend) continue;
    // Across the diagonal (0, 2): vertices 1 and 3.
    EXPECT_EQ(std::min(m.springs.a[s], m.springs.b[s]), 1);
    EXPECT_EQ(std::max(m.springs.a[s], m.springs.b[s]), 3);
    EXPECT_NEAR(m.springs.rest_length[s], std::sqrt(2.0), 1e-15);
  }
}

TEST(ClothMeshBuilder, RestLengthsAreScaledEdgeLengths) {
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "icosahedron.obj", v, f);
  SpringSet springs;
  springs.rest_length_scale = 0.8;
  springs.structural = {123.0, 0.5};
  springs.bend = {7.0, 0.125};
  const Model m = make_from_mesh(v, f, springs, 2.0);
  // Icosahedron of circumradius 1: edge 4 / sqrt(10 + 2 sqrt 5); the vertices opposite an edge
  // are at the "second-neighbour" distance, the golden ratio times the edge. The file's
  // coordinates are read in single precision, hence the 1e-6 on the closed forms.
  const double edge = 4.0 / std::sqrt(10.0 + 2.0 * std::sqrt(5.0));
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const bool bend = m.springs.type[s] == SpringType::Bend;
    EXPECT_NEAR(m.springs.rest_length[s], 0.8 * (bend ? phi * edge : edge), 1e-6) << s;
    EXPECT_NEAR(m.springs.rest_length[s], 0.8 * spring_length(m, s), 1e-14) << s;
    EXPECT_EQ(m.springs.ks[s], bend ? 7.0 : 123.0);
    EXPECT_EQ(m.springs.kd[s], bend ? 0.125 : 0.5);
  }
  EXPECT_NEAR(m.mass.minCoeff(), 2.0 / 12.0, 1e-6);
  EXPECT_NEAR(m.mass.maxCoeff(), 2.0 / 12.0, 1e-6);
  EXPECT_NEAR(m.mass.sum(), 2.0, 1e-14);
}

TEST(ClothMeshBuilder, AreaWeightedMasses) {
  // Unit square of 2 x 2 quads, each split along its (a, c) diagonal: 8 triangles of area 1/8,
  // so a vertex gets total_mass * (its triangle count) / 24. Counts by hand, row by row.
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "square_2x2.stl", v, f);
  const Model m = make_from_mesh(v, f, SpringSet{}, 4.8);
  const double counts[3][3] = {{2, 3, 1}, {3, 6, 3}, {1, 3, 2}};
  for (int k = 0; k < 9; ++k) {
    const int i = static_cast<int>(std::lround(2 * v(k, 1))), j = static_cast<int>(std::lround(2 * v(k, 0)));
    EXPECT_NEAR(m.mass[k], 4.8 * counts[i][j] / 24.0, 1e-14) << "vertex " << k;
  }

  // Unequal areas: triangles (0, 1, 2) of area 1/2 and (0, 2, 3) of area 3/2.
  Points q(4, 3);
  q << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 3, 0;
  Triangles g(2, 3);
  g << 0, 1, 2, 0, 2, 3;
  const Model u = make_from_mesh(q, g, SpringSet{}, 6.0);  // 3 kg per unit area
  EXPECT_NEAR(u.mass[0], 3.0 * 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(u.mass[1], 3.0 * 0.5 / 3.0, 1e-14);
  EXPECT_NEAR(u.mass[2], 3.0 * 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(u.mass[3], 3.0 * 1.5 / 3.0, 1e-14);
}

TEST(ClothMeshBuilder, PerVertexMassesAreUsed) {
  Points v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  Eigen::VectorXd mass(4);
  mass << 1, 2, 3, 4;
  const Model m = make_from_mesh(v, f, SpringSet{}, 0.0, mass);
  EXPECT_EQ(m.mass, mass);
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0, Eigen::VectorXd::Ones(3)); }, {"mass", "3", "4"});
  mass[2] = -1.0;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0, mass); }, {"mass[2]"});
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, -2.0); }, {"total_mass", "-2"});
}

TEST(ClothMeshBuilder, NonManifoldFilesNameTheEdgeOrVertex) {
  Points v;
  Triangles f;
  read_triangle_mesh(kMeshDir + "fin_nonmanifold_edge.obj", v, f);
  ASSERT_EQ(f.rows(), 3);
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); },
               {"edge (0, 1)", "3 triangles", "0, 1, 2", "non-manifold"});
  read_triangle_mesh(kMeshDir + "bowtie_nonmanifold_vertex.off", v, f);
  ASSERT_EQ(f.rows(), 2);
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"vertex 0", "non-manifold"});
}

TEST(ClothMeshBuilder, FaceThatOpenMeshRejectsIsNamed) {
  // A closed fan around vertex 0, then triangle 4 that touches vertex 0 from outside the fan:
  // every edge is manifold, but vertex 0 would get two fans and OpenMesh's add_face refuses it.
  Points v(7, 3);
  v << 0, 0, 1, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0, 0, 3, 1, 1, 3;
  Triangles f(5, 3);
  f << 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 0, 5, 6;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0, Eigen::VectorXd::Ones(7)); },
               {"triangle 4", "non-manifold"});
}

TEST(ClothMeshBuilder, BadTrianglesAreNamed) {
  Points v(4, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 4;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"triangle 1", "corner 2", "vertex 4"});
  f << 0, 1, 2, 0, 2, 2;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"triangle 1", "repeats"});
  f << 0, 1, 2, 0, 2, 3;
  Points collinear = v;
  collinear.row(3) << 2, 2, 0;  // on the line through 0 and 2
  expect_error([&] { make_from_mesh(collinear, f, SpringSet{}, 1.0); }, {"triangle 1", "zero area"});
  Points nan = v;
  nan(2, 1) = std::nan("");
  expect_error([&] { make_from_mesh(nan, f, SpringSet{}, 1.0); }, {"vertex 2", "y"});
  f << 0, 1, 2, 0, 3, 2;  // both traverse 2 -> 0
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"triangles 0 and 1", "edge (0, 2)", "orientation"});
  f << 0, 1, 2, 2, 1, 0;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"triangles 0 and 1", "same three vertices"});
  expect_error([&] { make_from_mesh(v, Triangles(0, 3), SpringSet{}, 1.0); }, {"no triangles"});
}

TEST(ClothMeshBuilder, IsolatedVertexNeedsGivenMasses) {
  Points v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5;
  Triangles f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  expect_error([&] { make_from_mesh(v, f, SpringSet{}, 1.0); }, {"vertex 4", "no triangle"});
  const Model m = make_from_mesh(v, f, SpringSet{}, 1.0, Eigen::VectorXd::Ones(5));
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.springs.size(), 6u);
}

TEST(ClothMeshBuilder, ReaderErrorsNameTheFile) {
  Points v;
  Triangles f;
  expect_error([&] { read_triangle_mesh(kMeshDir + "no_such_mesh.obj", v, f); }, {"no_such_mesh.obj", "cannot open"});
  expect_error([&] { read_triangle_mesh(kMeshDir + "README.md", v, f); }, {"README.md", "extension"});
  expect_error([&] { read_triangle_mesh(kMeshDir + "square_2x2_quads.obj", v, f); },
               {"square_2x2_quads.obj", "face 0", "4 vertices"});
  const std::string garbage = testing::TempDir() + "animkit_garbage_mesh.off";
  {
    std::ofstream out(garbage);
    out << "this is not an OFF file\n";
  }
  expect_error([&] { read_triangle_mesh(garbage, v, f); }, {"animkit_garbage_mesh.off"});
  std::remove(garbage.c_str());
}

// ---------------------------------------------------------------------------------------------
// Line networks

TEST(ClothLineNetwork, TwoMassExercise) {
  Points x(2, 3);
  x << 0, 0, 0, 0.3, 0.4, 0;  // 0.5 m apart
  Eigen::Matrix<int, Eigen::Dynamic, 2> seg(1, 2);
  seg << 0, 1;
  Eigen::VectorXd mass(2);
  mass << 1.0, 3.0;
  const Model m = make_line_network(x, seg, SpringParams{40.0, 0.7}, 0.8, 0.0, mass);
  ASSERT_EQ(m.springs.size(), 1u);
  EXPECT_EQ(m.springs.a[0], 0);
  EXPECT_EQ(m.springs.b[0], 1);
  EXPECT_NEAR(m.springs.rest_length[0], 0.4, 1e-15);
  EXPECT_EQ(m.springs.ks[0], 40.0);
  EXPECT_EQ(m.springs.kd[0], 0.7);
  EXPECT_EQ(m.springs.type[0], SpringType::Structural);
  EXPECT_EQ(m.mass, mass);
  EXPECT_EQ(m.triangles.rows(), 0);
  EXPECT_TRUE(m.pinned.empty());
}

TEST(ClothLineNetwork, RopeHasEvenMass) {
  const int n = 11;
  Points x(n, 3);
  Eigen::Matrix<int, Eigen::Dynamic, 2> seg(n - 1, 2);
  for (int i = 0; i < n; ++i) x.row(i) << 0.1 * i, 0.0, 1.0;
  for (int i = 0; i + 1 < n; ++i) seg.row(i) << i, i + 1;
  const Model m = make_line_network(x, seg, SpringParams{}, 1.0, 2.2);
  EXPECT_EQ(m.springs.size(), static_cast<std::size_t>(n - 1));
  EXPECT_NEAR(m.mass.sum(), 2.2, 1e-14);
  EXPECT_DOUBLE_EQ(m.mass.maxCoeff(), 0.2);
  EXPECT_DOUBLE_EQ(m.mass.minCoeff(), 0.2);
  for (std::size_t s = 0; s < m.springs.size(); ++s) EXPECT_NEAR(m.springs.rest_length[s], 0.1, 1e-15);
}

TEST(ClothLineNetwork, BadSegmentsAreNamed) {
  Points x(3, 3);
  x << 0, 0, 0, 1, 0, 0, 1, 0, 0;  // vertices 1 and 2 coincide
  Eigen::Matrix<int, Eigen::Dynamic, 2> seg(2, 2);
  seg << 0, 1, 1, 3;
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0); }, {"segment 1", "end 1", "vertex 3"});
  seg << 0, 1, -1, 0;
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0); }, {"segment 1", "end 0", "-1"});
  seg << 0, 0, 0, 1;
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0); }, {"segment 0", "itself"});
  seg << 0, 1, 1, 2;
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0); }, {"segment 1", "zero length"});
  seg << 0, 1, 0, 2;
  expect_error([&] { make_line_network(x, seg, SpringParams{}, -1.0, 1.0); }, {"rest_length_scale"});
  expect_error([&] { make_line_network(x, seg, SpringParams{-5.0, 0.0}, 1.0, 1.0); }, {"ks"});
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0, Eigen::VectorXd::Ones(2)); },
               {"mass", "2"});
  x(2, 0) = std::nan("");
  expect_error([&] { make_line_network(x, seg, SpringParams{}, 1.0, 1.0); }, {"vertex 2"});
}

}  // namespace
}  // namespace animkit::cloth
