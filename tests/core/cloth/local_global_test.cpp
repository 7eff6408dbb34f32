// Liu et al. 2013 local/global implicit Euler against Newton's converged backward Euler step, an
// independent evaluation of its objective, the two-mass closed form and the exact energy decay of
// backward Euler on a harmonic oscillator.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/SparseCholesky>

#include <cmath>
#include <random>
#include <vector>

#include "cloth/implicit_euler.h"
#include "cloth/local_global.h"
#include "cloth/sparse_llt3.h"
#include "common/error.h"
#include "cloth_test_scenes.h"
#include "hand_grid.h"
#include "two_mass.h"

namespace animkit::cloth {
namespace {

using test::initial_state;
using test::loglog_slope;

constexpr double kPi = 3.14159265358979323846;

IntegratorOptions lg_options(int iterations, double tolerance) {
  IntegratorOptions o;
  o.max_iterations = iterations;
  o.tolerance = tolerance;
  return o;
}

// Without spring damping both solve the same backward Euler step (air damping is implicit in
// both): x1 agrees to 1e-9 relative to the step's displacement |x1 - x0|.
TEST(ClothLocalGlobal, ConvergesToNewtonsBackwardEulerStep) {
  const Model m = test::perturbed_grid_5x5(0.0, 21, 0.2);
  for (double air : {0.0, 0.8}) {
    ForceField field;
    field.air_damping = air;
    const System sys(m, field);
    const double h = 1.0 / 30;
    IntegratorOptions newton_options;
    newton_options.implicit_solve = ImplicitSolve::Newton;
    newton_options.tolerance = 1e-13;
    newton_options.max_iterations = 50;
    auto newton = make_implicit_euler(newton_options);
    State a = initial_state(m);
    const StepReport rn = newton->step(sys, a, h);
    ASSERT_TRUE(rn.converged) << rn.stop_reason;

    LocalGlobalIntegrator lg(lg_options(5000, 0.0));
    State b = initial_state(m);
    const StepReport rl = lg.step(sys, b, h);
    EXPECT_EQ(rl.iterations, 5000);
    EXPECT_EQ(rl.stop_reason, "max iterations");
    const double displacement = (a.x - m.x0).norm();
    EXPECT_LT((b.x - a.x).norm(), 1e-9 * displacement) << "air damping " << air;
    EXPECT_LT((b.v - a.v).norm(), 1e-9 * displacement / h) << "air damping " << air;
  }
}

// g(x) = 1/2 sum_free m |x - y|^2 + h^2 (E_spring(x) - sum_free m g.x), evaluated with
// System::potentials; and g never increases over the iterations.
TEST(ClothLocalGlobal, ObjectiveMatchesIndependentEvaluationAndDecreasesMonotonically) {
  const Model m = test::perturbed_grid_5x5(0.0, 4, 0.3);
  const System sys(m, ForceField{});
  const double h = 1.0 / 30;
  LocalGlobalIntegrator lg(lg_options(10, 0.0));
  State s = initial_state(m);
  for (int step = 0; step < 5; ++step) {
    const State before = s;
    const StepReport r = lg.step(sys, s, h);
    const std::vector<double>& g = lg.objectives();
    ASSERT_EQ(g.size(), 11u);
    for (std::size_t k = 1; k < g.size(); ++k) {
      EXPECT_LE(g[k], g[k - 1] + 1e-13 * std::abs(g[k - 1])) << "step " << step << " iteration " << k;
    }
    EXPECT_LT(g.back(), g.front());
    EXPECT_EQ(r.objective, g.back());

    const auto mask = m.pinned_mask();
    const Vec3 grav = sys.field().gravity;
    double inertia = 0.0, external = 0.0;
    for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
      if (mask[static_cast<std::size_t>(i)]) continue;
      const Vec3 y = before.x.row(i).transpose() + h * before.v.row(i).transpose();
      inertia += 0.5 * m.mass[i] * (s.x.row(i).transpose() - y).squaredNorm();
      external -= m.mass[i] * grav.dot(s.x.row(i).transpose());
    }
    const Potentials pot = sys.potentials(s.x);
    const double spring = pot.spring[0] + pot.spring[1] + pot.spring[2];
    const double expected = inertia + h * h * (spring + external);
    EXPECT_NEAR(r.objective, expected, 1e-12 * std::abs(expected)) << "step " << step;
  }
}

TEST(ClothLocalGlobal, StopsAtTheObjectiveTolerance) {
  const Model m = test::perturbed_grid_5x5(0.0, 8, 0.1);
  const System sys(m, ForceField{});
  LocalGlobalIntegrator lg(lg_options(1000, 1e-6));
  State s = initial_state(m);
  const StepReport r = lg.step(sys, s, 1.0 / 30);
  EXPECT_EQ(r.stop_reason, "tolerance");
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 1);
  EXPECT_LT(r.iterations, 1000);
  EXPECT_LE(r.residual, 1e-6);
  const std::vector<double>& g = lg.objectives();
  const double last = g[g.size() - 2] - g.back(), total = g.front() - g.back();
  EXPECT_NEAR(r.residual, last / total, 1e-15);
}

TEST(ClothLocalGlobal, RefactorizesOnlyWhenTheMatrixChanges) {
  Model m = test::perturbed_grid_5x5(0.0, 2, 0.1);
  LocalGlobalIntegrator lg(lg_options(5, 0.0));
  State s = initial_state(m);
  {
    const System sys(m, ForceField{});
    lg.step(sys, s, 0.01);
    lg.step(sys, s, 0.01);
    lg.step(sys, s, 0.01);
    EXPECT_EQ(lg.factorizations(), 1);
    EXPECT_FALSE(lg.prepare(sys, 0.01));
    lg.step(sys, s, 0.02);  // h changed
    EXPECT_EQ(lg.factorizations(), 2);
    lg.invalidate();
    lg.step(sys, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 3);
    ForceField damped;
    damped.air_damping = 0.5;
    const System sys_damped(m, damped);  // air damping changed
    lg.step(sys_damped, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 4);
    // Rest lengths and spring damping do not enter the matrix.
    m.springs.rest_length[3] *= 1.1;
    m.springs.kd[3] = 0.5;
    lg.step(sys_damped, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 4);
  }
  m.springs.ks[5] *= 2.0;  // stiffness changed (same model object)
  {
    const System sys(m, ForceField{});
    lg.step(sys, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 5);
  }
  m.pinned = {0};  // pins changed
  {
    const System sys(m, ForceField{});
    lg.step(sys, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 6);
    lg.step(sys, s, 0.02);
    EXPECT_EQ(lg.factorizations(), 6);
  }
}

TEST(ClothLocalGlobal, PinnedVerticesAreExact) {
  Model m = test::perturbed_grid_5x5(0.4, 3, 0.1);
  const Vec3 start = m.x0.row(m.pinned[1]).transpose();
  m.pin_paths.resize(m.pinned.size());
  m.pin_paths[1] = [start](double t) {
    return Vec3(start + Vec3(0.0, 0.1 * std::sin(2 * kPi * t), -0.2 * t));
  };
  ForceField field;
  field.air_damping = 0.3;
  const System sys(m, field);
  LocalGlobalIntegrator lg(lg_options(10, 0.0));
  State s = initial_state(m);
  for (int k = 0; k < 20; ++k) {
    lg.step(sys, s, 1.0 / 60);
    EXPECT_EQ(s.x.row(m.pinned[0]), m.x0.row(m.pinned[0]));
    EXPECT_EQ(s.v.row(m.pinned[0]).norm(), 0.0);
    EXPECT_EQ(s.x.row(m.pinned[1]), m.pin_position(1, s.t).transpose());
  }
  EXPECT_TRUE(s.x.allFinite());
}

TEST(ClothLocalGlobal, EveryVertexPinned) {
  Model m = test::perturbed_grid_5x5(0.0, 3, 0.1);
  m.pinned.clear();
  for (int i = 0; i < m.num_vertices(); ++i) m.pinned.push_back(i);
  const System sys(m, ForceField{});
  LocalGlobalIntegrator lg(lg_options(10, 0.0));
  State s = initial_state(m);
  lg.step(sys, s, 0.01);
  EXPECT_EQ(s.x, m.x0);
  EXPECT_EQ(s.v.norm(), 0.0);
}

// One spring along x, vertex 0 pinned: backward Euler divides the oscillator's energy by
// 1 + (omega h)^2 per step; the local step is exact here (the spring keeps its direction), so the
// converged local/global step reproduces it at omega h = 10.
TEST(ClothLocalGlobal, ExactBackwardEulerDecayFarBeyondTheExplicitBound) {
  const Model m = test::pinned_spring_oscillator();
  const System sys(m, ForceField{Vec3::Zero()});
  const auto energy = test::pinned_spring_energy;
  LocalGlobalIntegrator lg(lg_options(10, 1e-14));
  State s = initial_state(m);
  for (int k = 0; k < 4; ++k) {
    const double before = energy(s);
    lg.step(sys, s, 1.0);
    EXPECT_NEAR(energy(s) / before, 1.0 / 101.0, 1e-9);
    EXPECT_EQ(s.x.row(0).norm(), 0.0);
  }
}

// Spring damping is explicit, the springs implicit: still first order on the two-mass exercise.
TEST(ClothLocalGlobal, FirstOrderOnTheDampedTwoMassExercise) {
  test::TwoMass p;  // m1 = 1, m2 = 2, ks = 50, kd = 0.5
  p.v2 = Vec3(-0.3, 0.0, 0.0);
  const test::TwoMassSolution exact(p);
  const Model m = test::two_mass_model(p);
  const System sys(m, ForceField{Vec3::Zero()});
  const double T = 1.0;
  const test::TwoMassState ref = exact.at(T);
  std::vector<double> hs, errors;
  for (int n : {100, 200, 400, 800, 1600}) {
    LocalGlobalIntegrator lg(lg_options(100, 1e-14));
    State s = initial_state(m);
    for (int k = 0; k < n; ++k) lg.step(sys, s, T / n);
    hs.push_back(T / n);
    errors.push_back(std::max((s.x.row(0).transpose() - ref.p1).norm(),
                              (s.x.row(1).transpose() - ref.p2).norm()));
  }
  const double order = loglog_slope(hs, errors);
  EXPECT_GT(order, 0.9);
  EXPECT_LT(order, 1.1);
}

// Local steps, gathers and the triangular solves have no thread-dependent sums: positions are
// bitwise the same for 1 and 2 threads (only the reported objective may differ in rounding).
// The same holds for Baraff-Witkin CG (per-row products, serial dot products).
TEST(ClothLocalGlobal, PositionsDoNotDependOnTheThreadCount) {
  test::HandGrid g;
  g.nx = 46;  // 2116 vertices: above the parallel thresholds
  g.ny = 46;
  g.spacing = 0.02;
  g.kd = 0.01;
  const Model m = test::hand_grid(g);
  ForceField field;
  field.air_damping = 0.1;
  const System sys(m, field);
  const int threads = omp_get_max_threads();
  Points result[2][2];
  for (int run = 0; run < 2; ++run) {
    omp_set_num_threads(run == 0 ? 1 : 2);
    LocalGlobalIntegrator lg(lg_options(10, 0.0));
    IntegratorOptions cg_options;
    cg_options.cg_max_iterations = 20;
    auto cg = make_implicit_euler(cg_options);
    State a = initial_state(m), b = initial_state(m);
    lg.step(sys, a, 1.0 / 30);
    cg->step(sys, b, 1.0 / 30);
    result[run][0] = a.x;
    result[run][1] = b.x;
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(result[0][0], result[1][0]);
  EXPECT_EQ(result[0][1], result[1][1]);
  EXPECT_GT((result[0][0] - m.x0).norm(), 1e-3);
}

// M + h^2 L of a hand grid over all its vertices, plus a small random diagonal shift (so no two
// rows are alike); both triangles stored.
Eigen::SparseMatrix<double> grid_matrix(int nx, int ny, unsigned seed) {
  test::HandGrid g;
  g.nx = nx;
  g.ny = ny;
  const Model m = test::hand_grid(g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double h2 = 1.0 / 900.0;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < m.num_vertices(); ++i) t.emplace_back(i, i, m.mass[i] * (1.0 + U(rng)));
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const int a = m.springs.a[s], b = m.springs.b[s];
    const double k = h2 * m.springs.ks[s];
    t.emplace_back(a, a, k);
    t.emplace_back(b, b, k);
    t.emplace_back(a, b, -k);
    t.emplace_back(b, a, -k);
  }
  Eigen::SparseMatrix<double> A(m.num_vertices(), m.num_vertices());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// SparseLLT3 against Eigen's SimplicialLDLT (another factorization: L D L^T, its own AMD
// ordering and solves) and the residual, for every ordering and factorizer of this build, 1 to 3
// tree groups, on a 50 x 50 grid (2500 rows: above the size where the tree is split).
TEST(ClothSparseLLT3, SolvesThreeRightHandSidesAsAReferenceFactorization) {
  const Eigen::SparseMatrix<double> A = grid_matrix(50, 50, 5);
  const Eigen::Index n = A.rows();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) B(i, d) = U(rng);
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::MatrixXd X_ref = ldlt.solve(B);
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMatrix b = B;
  std::vector<SparseOrdering> orderings = {SparseOrdering::EigenAMD};
  std::vector<SparseFactorizer> factorizers = {SparseFactorizer::Eigen};
  if (have_cholmod()) {
    orderings.insert(orderings.end(), {SparseOrdering::CholmodAMD, SparseOrdering::CholmodMetis,
                                       SparseOrdering::CholmodNesdis});
    factorizers.push_back(SparseFactorizer::CholmodSupernodal);
  }
  for (SparseOrdering o : orderings) {
    for (SparseFactorizer f : factorizers) {
      for (int groups : {1, 2, 3}) {
        SparseLLT3 llt;
        llt.compute(A, o, f, groups);
        EXPECT_EQ(llt.size(), n);
        EXPECT_EQ(llt.num_groups(), groups);
        if (groups > 1) {
          EXPECT_GT(llt.top_nonzeros(), 0) << to_string(o);
          EXPECT_LT(llt.top_nonzeros(), llt.nonzeros() / 3) << to_string(o);
        }
        RowMatrix x(n, 3);
        llt.solve(b.data(), x.data());
        const Eigen::MatrixXd X = x;
        const std::string what = to_string(o) + " " + to_string(f) + " groups " + std::to_string(groups);
        EXPECT_LT((X - X_ref).norm(), 1e-11 * X_ref.norm()) << what;
        EXPECT_LT((A * X - B).norm(), 1e-12 * B.norm()) << what;
        // In place (b and x the same array) gives the same numbers.
        RowMatrix y = b;
        llt.solve(y.data(), y.data());
        EXPECT_EQ(y, x) << what;
      }
    }
  }
}

// The groups are fixed by compute(): the solve is bitwise the same on 1 and 2 threads.
TEST(ClothSparseLLT3, SolveDoesNotDependOnTheThreadCount) {
  const Eigen::SparseMatrix<double> A = grid_matrix(60, 45, 2);
  SparseLLT3 llt;
  llt.compute(A, default_ordering(), default_factorizer(), 2);
  ASSERT_GT(llt.top_nonzeros(), 0);
  std::vector<double> b(3 * static_cast<std::size_t>(A.rows()));
  for (std::size_t k = 0; k < b.size(); ++k) b[k] = std::sin(0.1 * static_cast<double>(k));
  const int threads = omp_get_max_threads();
  std::vector<double> x[2];
  for (int run = 0; run < 2; ++run) {
    omp_set_num_threads(run + 1);
    x[run].resize(b.size());
    llt.solve(b.data(), x[run].data());
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(x[0], x[1]);
}

// The supernodal solve (rows padded to four, dense blocks, the tree in two groups) against Eigen's
// SimplicialLLT on the same matrix, to 1e-12 relative, for every ordering and factorizer of this
// build; the layout really has supernodes wider than one column.
TEST(ClothSparseLLT3, PaddedSupernodalSolveMatchesSimplicialLLT) {
  const Eigen::SparseMatrix<double> A = grid_matrix(41, 37, 4);
  const Eigen::Index n = A.rows();
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  RowMatrix b(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) b(i, d) = std::cos(0.37 * static_cast<double>(3 * i + d)) + (d == 1 ? 2.0 : 0.0);
  }
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> reference(A);
  ASSERT_EQ(reference.info(), Eigen::Success);
  const Eigen::MatrixXd B = b;
  const Eigen::MatrixXd X_ref = reference.solve(B);
  std::vector<std::pair<SparseOrdering, SparseFactorizer>> cases = {{SparseOrdering::EigenAMD, SparseFactorizer::Eigen}};
  if (have_cholmod()) {
    cases.push_back({SparseOrdering::CholmodNesdis, SparseFactorizer::CholmodSupernodal});
    cases.push_back({SparseOrdering::CholmodAMD, SparseFactorizer::CholmodSupernodal});
  }
  for (const auto& [ordering, factorizer] : cases) {
    for (int groups : {1, 2}) {
      SparseLLT3 llt;
      llt.compute(A, ordering, factorizer, groups);
      const std::string what = to_string(ordering) + " " + to_string(factorizer) + " groups " + std::to_string(groups);
      EXPECT_LT(llt.num_supernodes(), n) << what;
      EXPECT_GE(llt.stored_entries(), llt.nonzeros()) << what;
      RowMatrix x(n, 3);
      llt.solve(b.data(), x.data());
      const Eigen::MatrixXd X = x;
      EXPECT_LT((X - X_ref).norm(), 1e-12 * X_ref.norm()) << what;
    }
  }
}

// CholmodLLT: one analysis, then numeric refactorizations of matrices with the same pattern; an
// indefinite one is reported (false), and a later positive definite one factorizes again.
TEST(ClothSparseLLT3, CholmodRefactorizesWithTheSameAnalysis) {
  if (!have_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  const Eigen::SparseMatrix<double> A = grid_matrix(20, 15, 6);
  const Eigen::Index n = A.rows();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  CholmodLLT llt;
  llt.analyze(A, SparseOrdering::CholmodNesdis, true);
  for (double scale : {1.0, 3.0}) {
    const Eigen::SparseMatrix<double> As = scale * A;
    ASSERT_TRUE(llt.refactorize(As));
    Eigen::VectorXd x;
    llt.solve(b, x);
    EXPECT_LT((As * x - b).norm(), 1e-12 * b.norm()) << scale;
  }
  Eigen::SparseMatrix<double> indefinite = A;
  indefinite.coeffRef(11, 11) = -1.0;
  EXPECT_FALSE(llt.refactorize(indefinite));
  ASSERT_TRUE(llt.refactorize(A));
  Eigen::VectorXd x;
  llt.solve(b, x);
  EXPECT_LT((A * x - b).norm(), 1e-12 * b.norm());
  EXPECT_THROW(llt.refactorize(grid_matrix(5, 5, 1)), Error);
}

// The local step's AVX-512 kernel (where the CPU has it) and its scalar kernel give the same
// positions bitwise (the objectives to rounding: the energy is summed in another order): a grid
// whose spring count is not a multiple of the 8 lanes, a pinned top row (springs to pinned ends
// and between pinned ones), a moving start, 3 steps.
TEST(ClothLocalGlobal, LocalStepKernelsAgreeBitwise) {
  test::HandGrid g;
  g.nx = 23;
  g.ny = 19;
  g.spacing = 0.03;
  Model m = test::hand_grid(g);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
    for (int d = 0; d < 3; ++d) m.v0(i, d) = 0.3 * U(rng);
  }
  ASSERT_NE(m.springs.size() % 8, 0u);
  m.pinned.clear();  // the top row and one vertex below it: springs between pinned vertices too
  for (int j = 0; j < g.nx; ++j) m.pinned.push_back((g.ny - 1) * g.nx + j);
  m.pinned.insert(m.pinned.begin(), (g.ny - 2) * g.nx + 4);
  for (int p : m.pinned) m.v0.row(p).setZero();
  ForceField field;
  const System sys(m, field);
  Points result[2];
  std::vector<double> objective[2];
  for (int k = 0; k < 2; ++k) {
    LocalGlobalIntegrator lg(lg_options(7, 0.0));
    lg.set_scalar_kernel(k == 1);
    State s = initial_state(m);
    for (int step = 0; step < 3; ++step) lg.step(sys, s, 1.0 / 60);
    result[k] = s.x;
    objective[k] = lg.objectives();
  }
  EXPECT_EQ(result[0], result[1]);
  ASSERT_EQ(objective[0].size(), objective[1].size());
  for (std::size_t k = 0; k < objective[0].size(); ++k) {
    EXPECT_NEAR(objective[0][k], objective[1][k], 1e-13 * std::abs(objective[1][0])) << k;
  }
  EXPECT_GT((result[0] - m.x0).norm(), 1e-3);
}

TEST(ClothSparseLLT3, RejectsBadMatrices) {
  SparseLLT3 llt;
  Eigen::SparseMatrix<double> rect(3, 4);
  EXPECT_THROW(llt.compute(rect, SparseOrdering::EigenAMD, SparseFactorizer::Eigen), Error);
  Eigen::SparseMatrix<double> A = grid_matrix(5, 5, 1);
  EXPECT_THROW(llt.compute(A, SparseOrdering::EigenAMD, SparseFactorizer::Eigen, 0), Error);
  A.coeffRef(7, 7) = -1.0;  // indefinite
  EXPECT_THROW(llt.compute(A, SparseOrdering::EigenAMD, SparseFactorizer::Eigen), Error);
  if (have_cholmod()) {
    EXPECT_THROW(llt.compute(A, SparseOrdering::CholmodNesdis, SparseFactorizer::CholmodSupernodal), Error);
  } else {
    EXPECT_THROW(llt.compute(grid_matrix(5, 5, 1), SparseOrdering::CholmodAMD, SparseFactorizer::Eigen), Error);
  }
}

// The local/global step against a direct transcription of Liu et al. 2013, eq. (14)-(15): L and J
// assembled as sparse matrices over all vertices, d_s = r_s (x_a - x_b)/|x_a - x_b|, the global
// step (M + h^2 L)_FF x_F = M y_F + h^2 (f_F + (J d)_F - L_FP x_P) solved by SimplicialLDLT; 10
// iterations from x = y, on a 46 x 46 grid with its top corners pinned and a moving start.
TEST(ClothLocalGlobal, MatchesADirectTranscriptionOfThePaper) {
  test::HandGrid g;
  g.nx = 46;
  g.ny = 46;
  g.spacing = 0.02;
  Model m = test::hand_grid(g);
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) m.v0(i, 2) = 0.5 * std::sin(0.37 * static_cast<double>(i));
  for (int p : m.pinned) m.v0.row(p).setZero();
  const System sys(m, ForceField{});
  const double h = 1.0 / 30, h2 = h * h;
  const int nv = m.num_vertices();
  const auto ns = static_cast<int>(m.springs.size());
  const auto mask = m.pinned_mask();
  std::vector<int> free_index(static_cast<std::size_t>(nv), -1);
  int nf = 0;
  for (int i = 0; i < nv; ++i) {
    if (!mask[static_cast<std::size_t>(i)]) free_index[static_cast<std::size_t>(i)] = nf++;
  }
  std::vector<Eigen::Triplet<double>> tl, tj;
  for (int s = 0; s < ns; ++s) {
    const int a = m.springs.a[static_cast<std::size_t>(s)], b = m.springs.b[static_cast<std::size_t>(s)];
    const double k = m.springs.ks[static_cast<std::size_t>(s)];
    tl.insert(tl.end(), {{a, a, k}, {b, b, k}, {a, b, -k}, {b, a, -k}});
    tj.insert(tj.end(), {{a, s, k}, {b, s, -k}});
  }
  Eigen::SparseMatrix<double> L(nv, nv), J(nv, ns), P(nf, nv);
  L.setFromTriplets(tl.begin(), tl.end());
  J.setFromTriplets(tj.begin(), tj.end());
  std::vector<Eigen::Triplet<double>> tp;
  for (int i = 0; i < nv; ++i) {
    if (free_index[static_cast<std::size_t>(i)] >= 0) tp.emplace_back(free_index[static_cast<std::size_t>(i)], i, 1.0);
  }
  P.setFromTriplets(tp.begin(), tp.end());  // selects the free rows
  Eigen::SparseMatrix<double> Mfull(nv, nv);
  Mfull.setIdentity();
  Mfull = m.mass.asDiagonal() * Mfull;
  const Eigen::SparseMatrix<double> A = P * (Mfull + h2 * L) * Eigen::SparseMatrix<double>(P.transpose());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  ASSERT_EQ(ldlt.info(), Eigen::Success);

  LocalGlobalIntegrator lg(lg_options(10, 0.0));
  State s = initial_state(m);
  for (int step = 0; step < 3; ++step) {
    const Eigen::MatrixXd y = s.x + h * s.v;
    Eigen::MatrixXd x = y;
    Eigen::MatrixXd fext = m.mass * sys.field().gravity.transpose();
    Eigen::MatrixXd d(ns, 3);
    for (int it = 0; it < 10; ++it) {
      for (int sp = 0; sp < ns; ++sp) {
        const int a = m.springs.a[static_cast<std::size_t>(sp)], b = m.springs.b[static_cast<std::size_t>(sp)];
        const Eigen::RowVector3d e = x.row(a) - x.row(b);
        d.row(sp) = m.springs.rest_length[static_cast<std::size_t>(sp)] * e / e.norm();
      }
      Eigen::MatrixXd pinned_part = Eigen::MatrixXd::Zero(nv, 3);
      for (int p : m.pinned) pinned_part.row(p) = x.row(p);
      const Eigen::MatrixXd rhs = P * (Mfull * y + h2 * (fext + J * d - L * pinned_part));
      const Eigen::MatrixXd xf = ldlt.solve(rhs);
      for (int i = 0; i < nv; ++i) {
        const int f = free_index[static_cast<std::size_t>(i)];
        if (f >= 0) x.row(i) = xf.row(f);
      }
    }
    const Points before = s.x;
    lg.step(sys, s, h);
    EXPECT_LT((s.x - x).norm(), 1e-10 * (x - before).norm()) << "step " << step;
    EXPECT_LT((s.x - x).norm(), 1e-11 * x.norm()) << "step " << step;
  }
}

TEST(ClothLocalGlobal, RejectsBadInput) {
  EXPECT_THROW(make_local_global(lg_options(0, 0.0)), Error);
  EXPECT_THROW(make_local_global(lg_options(10, -1.0)), Error);
  EXPECT_THROW(make_local_global(lg_options(10, std::nan(""))), Error);
  const Model m = test::perturbed_grid_5x5(0.0, 1, 0.0);
  const System sys(m, ForceField{});
  auto lg = make_local_global(lg_options(10, 0.0));
  EXPECT_EQ(lg->type(), IntegratorType::LocalGlobal);
  State s = initial_state(m);
  EXPECT_THROW(lg->step(sys, s, 0.0), Error);
  EXPECT_THROW(lg->step(sys, s, -0.1), Error);
  State wrong;
  wrong.x = Points::Zero(2, 3);
  wrong.v = Points::Zero(2, 3);
  EXPECT_THROW(lg->step(sys, wrong, 0.01), Error);
}

}  // namespace
}  // namespace animkit::cloth
