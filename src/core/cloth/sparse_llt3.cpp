// Sparse Cholesky with three right-hand sides at once (see cloth/sparse_llt3.h).
//
// Symbolic work (elimination tree, column counts) follows Davis, "Direct Methods for Sparse Linear
// Systems", SIAM 2006 (cs_etree, the row subtrees of cs_ereach). The tree split is a greedy
// subtree-to-group mapping: the heaviest subtree of the frontier is opened (its root moves to the
// top) while that lowers top + max over groups of the work, groups filled largest first.
#include "cloth/sparse_llt3.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numeric>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#ifdef ANIMKIT_HAVE_CHOLMOD
#include <cholmod.h>
#endif

#include "common/error.h"

namespace animkit::cloth {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Solves below this size stay on the calling thread.
constexpr int kParallelMin = 2048;

// Widest supernode (columns) of the solve layout; wider runs are cut (the backward solve keeps
// one row of partial sums per column of a supernode on the stack).
constexpr int kMaxWidth = 128;

// Elimination tree and column counts of L (diagonal included) of the symmetric pattern of A
// (both triangles stored; the entries above the diagonal of each column are used).
void symbolic(const SparseMatrix& A, std::vector<int>& parent, std::vector<long>& count) {
  const int n = static_cast<int>(A.cols());
  parent.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> ancestor(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
      int i = static_cast<int>(it.row());
      while (i != -1 && i < k) {
        const int next = ancestor[static_cast<std::size_t>(i)];
        ancestor[static_cast<std::size_t>(i)] = k;
        if (next == -1) parent[static_cast<std::size_t>(i)] = k;
        i = next;
      }
    }
  }
  count.assign(static_cast<std::size_t>(n), 1);
  std::vector<int> flag(static_cast<std::size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    flag[static_cast<std::size_t>(k)] = k;
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
      for (int j = static_cast<int>(it.row()); j < k && flag[static_cast<std::size_t>(j)] != k;
           j = parent[static_cast<std::size_t>(j)]) {
        flag[static_cast<std::size_t>(j)] = k;
        ++count[static_cast<std::size_t>(j)];  // L(k, j) != 0
      }
    }
  }
}

#ifdef ANIMKIT_HAVE_CHOLMOD
// CHOLMOD's view (no copy) of the lower triangle of the symmetric A, kept in `lower`.
cholmod_sparse lower_view(const SparseMatrix& A, SparseMatrix& lower) {
  lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cholmod_sparse view{};
  view.nrow = view.ncol = static_cast<std::size_t>(A.rows());
  view.nzmax = static_cast<std::size_t>(lower.nonZeros());
  view.p = lower.outerIndexPtr();
  view.i = lower.innerIndexPtr();
  view.x = lower.valuePtr();
  view.stype = -1;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}
#endif

// Fill-reducing ordering: order[k] = the original row at position k.
std::vector<int> fill_reducing(const SparseMatrix& A, SparseOrdering ordering) {
  const int n = static_cast<int>(A.cols());
  std::vector<int> order(static_cast<std::size_t>(n));
  if (ordering == SparseOrdering::EigenAMD) {
    // Eigen's convention (SimplicialCholesky): P = inverse of the AMD permutation, A -> P A P^T,
    // row i goes to position P(i).
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> Pinv;
    Eigen::AMDOrdering<int> amd;
    const SparseMatrix lower = A.triangularView<Eigen::Lower>();
    amd(lower.selfadjointView<Eigen::Lower>(), Pinv);
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P = Pinv.inverse();
    for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(P.indices()[i])] = i;
    return order;
  }
#ifdef ANIMKIT_HAVE_CHOLMOD
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;  // solvers never print: failures come back as animkit::Error
  c.nmethods = 1;
  c.method[0].ordering = ordering == SparseOrdering::CholmodAMD     ? CHOLMOD_AMD
                         : ordering == SparseOrdering::CholmodMetis ? CHOLMOD_METIS
                                                                    : CHOLMOD_NESDIS;
  c.postorder = 1;
  c.supernodal = CHOLMOD_SIMPLICIAL;
  SparseMatrix lower;
  cholmod_sparse view = lower_view(A, lower);
  cholmod_factor* F = cholmod_analyze(&view, &c);
  const bool ok = F != nullptr && c.status == CHOLMOD_OK;
  if (ok) {
    const int* perm = static_cast<const int*>(F->Perm);
    std::copy(perm, perm + n, order.begin());
  }
  if (F != nullptr) cholmod_free_factor(&F, &c);
  cholmod_finish(&c);
  require(ok, "SparseLLT3: CHOLMOD analysis (ordering ", to_string(ordering), ") failed for n = ", n);
  return order;
#else
  fail("SparseLLT3: ordering ", to_string(ordering), " needs CHOLMOD, which this build lacks");
#endif
}

// Row i of A goes to position pos[i]: returns P A P^T (both triangles).
SparseMatrix permuted(const SparseMatrix& A, const std::vector<int>& pos) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(A.nonZeros()));
  for (int j = 0; j < A.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
      t.emplace_back(pos[static_cast<std::size_t>(it.row())], pos[static_cast<std::size_t>(j)], it.value());
    }
  }
  SparseMatrix B(A.rows(), A.cols());
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

}  // namespace

std::string to_string(SparseOrdering ordering) {
  switch (ordering) {
    case SparseOrdering::EigenAMD: return "EigenAMD";
    case SparseOrdering::CholmodAMD: return "CholmodAMD";
    case SparseOrdering::CholmodMetis: return "CholmodMetis";
    case SparseOrdering::CholmodNesdis: return "CholmodNesdis";
  }
  return "unknown";
}

std::string to_string(SparseFactorizer factorizer) {
  switch (factorizer) {
    case SparseFactorizer::Eigen: return "Eigen";
    case SparseFactorizer::CholmodSupernodal: return "CholmodSupernodal";
  }
  return "unknown";
}

bool have_cholmod() {
#ifdef ANIMKIT_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

SparseOrdering default_ordering() {
  return have_cholmod() ? SparseOrdering::CholmodNesdis : SparseOrdering::EigenAMD;
}

SparseFactorizer default_factorizer() {
  return have_cholmod() ? SparseFactorizer::CholmodSupernodal : SparseFactorizer::Eigen;
}

#ifdef ANIMKIT_HAVE_CHOLMOD
struct CholmodLLT::Impl {
  cholmod_common c;
  cholmod_factor* F = nullptr;
  cholmod_dense *B = nullptr, *X = nullptr, *Y = nullptr, *E = nullptr;
  cholmod_dense *B1 = nullptr, *X1 = nullptr, *Y1 = nullptr, *E1 = nullptr;  // one column
  SparseMatrix lower;
  Impl() {
    cholmod_start(&c);
    c.print = 0;
  }
  ~Impl() {
    clear();
    cholmod_finish(&c);
  }
  void clear() {
    if (F != nullptr) cholmod_free_factor(&F, &c);
    for (cholmod_dense** d : {&B, &X, &Y, &E, &B1, &X1, &Y1, &E1}) {
      if (*d != nullptr) cholmod_free_dense(d, &c);
    }
  }
};

CholmodLLT::CholmodLLT() : impl_(new Impl) {}
CholmodLLT::~CholmodLLT() { delete impl_; }

void CholmodLLT::analyze(const SparseMatrix& A, SparseOrdering ordering, bool supernodal) {
  require(ordering != SparseOrdering::EigenAMD, "CholmodLLT: ordering ", to_string(ordering),
          " is not a CHOLMOD ordering");
  require(A.rows() == A.cols() && A.rows() >= 1, "CholmodLLT: matrix must be square and non-empty (it is ",
          A.rows(), " by ", A.cols(), ")");
  Impl& p = *impl_;
  p.clear();
  cholmod_common& c = p.c;
  c.nmethods = 1;
  c.method[0].ordering = ordering == SparseOrdering::CholmodAMD     ? CHOLMOD_AMD
                         : ordering == SparseOrdering::CholmodMetis ? CHOLMOD_METIS
                                                                    : CHOLMOD_NESDIS;
  c.postorder = 1;
  c.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  c.final_ll = 1;
  c.quick_return_if_not_posdef = 1;
  cholmod_sparse view = lower_view(A, p.lower);
  p.F = cholmod_analyze(&view, &c);
  const bool ok = p.F != nullptr && c.status == CHOLMOD_OK;
  if (!ok && p.F != nullptr) cholmod_free_factor(&p.F, &c);
  require(ok, "CholmodLLT: analysis failed (matrix of size ", A.rows(), ")");
  p.B = cholmod_allocate_dense(static_cast<std::size_t>(A.rows()), 3, static_cast<std::size_t>(A.rows()),
                               CHOLMOD_REAL, &c);
}

void CholmodLLT::compute(const SparseMatrix& A, SparseOrdering ordering, bool supernodal) {
  analyze(A, ordering, supernodal);
  require(refactorize(A), "CholmodLLT: factorization failed (matrix of size ", A.rows(), ")");
}

bool CholmodLLT::refactorize(const SparseMatrix& A) {
  Impl& p = *impl_;
  require(p.F != nullptr && A.rows() == static_cast<Eigen::Index>(p.F->n) && A.cols() == A.rows(),
          "CholmodLLT: refactorize needs a prior analyze() of a matrix of the same size (it is ", A.rows(), " by ",
          A.cols(), ")");
  cholmod_sparse view = lower_view(A, p.lower);
  return cholmod_factorize(&view, p.F, &p.c) && p.c.status == CHOLMOD_OK && p.F->minor == p.F->n;
}

void CholmodLLT::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  Impl& p = *impl_;
  require(p.F != nullptr && b.size() == static_cast<Eigen::Index>(p.F->n),
          "CholmodLLT: right-hand side must have n entries after compute() (it has ", b.size(), ")");
  if (p.B1 == nullptr) p.B1 = cholmod_allocate_dense(p.F->n, 1, p.F->n, CHOLMOD_REAL, &p.c);
  std::copy(b.data(), b.data() + b.size(), static_cast<double*>(p.B1->x));
  require(cholmod_solve2(CHOLMOD_A, p.F, p.B1, nullptr, &p.X1, nullptr, &p.Y1, &p.E1, &p.c) != 0,
          "CholmodLLT: solve failed");
  x.resize(b.size());
  const double* r = static_cast<const double*>(p.X1->x);
  std::copy(r, r + x.size(), x.data());
}

void CholmodLLT::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  Impl& p = *impl_;
  require(p.F != nullptr && b.rows() == static_cast<Eigen::Index>(p.F->n) && b.cols() == 3,
          "CholmodLLT: right-hand side must be n by 3 after compute() (it is ", b.rows(), " by ", b.cols(), ")");
  std::copy(b.data(), b.data() + b.size(), static_cast<double*>(p.B->x));
  require(cholmod_solve2(CHOLMOD_A, p.F, p.B, nullptr, &p.X, nullptr, &p.Y, &p.E, &p.c) != 0,
          "CholmodLLT: solve failed");
  x.resize(b.rows(), 3);
  const double* r = static_cast<const double*>(p.X->x);
  std::copy(r, r + x.size(), x.data());
}

double CholmodLLT::nonzeros() const { return impl_->c.lnz; }
#else
struct CholmodLLT::Impl {};
CholmodLLT::CholmodLLT() : impl_(nullptr) {}
CholmodLLT::~CholmodLLT() = default;
void CholmodLLT::compute(const SparseMatrix&, SparseOrdering, bool) {
  fail("CholmodLLT: this build lacks CHOLMOD");
}
void CholmodLLT::analyze(const SparseMatrix&, SparseOrdering, bool) { fail("CholmodLLT: this build lacks CHOLMOD"); }
bool CholmodLLT::refactorize(const SparseMatrix&) { fail("CholmodLLT: this build lacks CHOLMOD"); }
void CholmodLLT::solve(const Eigen::MatrixXd&, Eigen::MatrixXd&) { fail("CholmodLLT: this build lacks CHOLMOD"); }
void CholmodLLT::solve(const Eigen::VectorXd&, Eigen::VectorXd&) { fail("CholmodLLT: this build lacks CHOLMOD"); }
double CholmodLLT::nonzeros() const { return 0.0; }
#endif

Eigen::Index SparseLLT3::top_nonzeros() const { return top_nnz_; }

void SparseLLT3::compute(const SparseMatrix& A, SparseOrdering ordering, SparseFactorizer factorizer, int groups) {
  require(A.rows() == A.cols() && A.rows() >= 1, "SparseLLT3: matrix must be square and non-empty (it is ",
          A.rows(), " by ", A.cols(), ")");
  require(groups >= 1, "SparseLLT3: groups = ", groups, " must be >= 1");
  const int n = static_cast<int>(A.rows());
  n_ = n;

  // 1. Fill-reducing ordering, its elimination tree and the work (nonzeros of L) of each subtree.
  const std::vector<int> order0 = fill_reducing(A, ordering);
  std::vector<int> pos0(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) pos0[static_cast<std::size_t>(order0[static_cast<std::size_t>(k)])] = k;
  std::vector<int> parent;
  std::vector<long> count;
  symbolic(permuted(A, pos0), parent, count);
  std::vector<long> work(count);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
  std::vector<int> roots;
  for (int j = 0; j < n; ++j) {  // children come before their parents
    const int p = parent[static_cast<std::size_t>(j)];
    if (p >= 0) {
      work[static_cast<std::size_t>(p)] += work[static_cast<std::size_t>(j)];
      children[static_cast<std::size_t>(p)].push_back(j);
    } else {
      roots.push_back(j);
    }
  }
  const long total = std::accumulate(count.begin(), count.end(), 0L);

  // 2. Split the tree: frontier subtrees mapped to groups (largest first, to the lightest group).
  std::vector<int> frontier = roots, best_frontier;
  long top_work = 0, best_cost = total + 1;
  std::vector<int> assignment, best_assignment;
  auto evaluate = [&]() {
    std::vector<int> idx(frontier.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
      return work[static_cast<std::size_t>(frontier[static_cast<std::size_t>(a)])] >
             work[static_cast<std::size_t>(frontier[static_cast<std::size_t>(b)])];
    });
    std::vector<long> load(static_cast<std::size_t>(groups), 0);
    assignment.assign(frontier.size(), 0);
    for (int k : idx) {
      const auto g = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
      assignment[static_cast<std::size_t>(k)] = static_cast<int>(g);
      load[g] += work[static_cast<std::size_t>(frontier[static_cast<std::size_t>(k)])];
    }
    const long cost = top_work + *std::max_element(load.begin(), load.end());
    if (cost < best_cost) {
      best_cost = cost;
      best_frontier = frontier;
      best_assignment = assignment;
    }
  };
  evaluate();
  if (groups > 1 && n >= kParallelMin) {
    while (!frontier.empty() && frontier.size() <= static_cast<std::size_t>(64 * groups)) {
      const auto heaviest = std::max_element(frontier.begin(), frontier.end(), [&](int a, int b) {
        return work[static_cast<std::size_t>(a)] < work[static_cast<std::size_t>(b)];
      });
      const int r = *heaviest;
      frontier.erase(heaviest);
      top_work += count[static_cast<std::size_t>(r)];
      for (int ch : children[static_cast<std::size_t>(r)]) frontier.push_back(ch);
      evaluate();
      if (2 * top_work > total) break;
    }
  }

  // 3. Final numbering: group 0's subtrees, ..., then the top; inside each part by increasing
  // position in the fill-reducing ordering (children before parents, so the fill is unchanged).
  std::vector<int> group_of(static_cast<std::size_t>(n), groups);  // groups = top
  {
    std::vector<int> stack;
    for (std::size_t k = 0; k < best_frontier.size(); ++k) {
      stack.push_back(best_frontier[k]);
      while (!stack.empty()) {
        const int j = stack.back();
        stack.pop_back();
        group_of[static_cast<std::size_t>(j)] = best_assignment[k];
        for (int ch : children[static_cast<std::size_t>(j)]) stack.push_back(ch);
      }
    }
  }
  group_start_.assign(static_cast<std::size_t>(groups) + 1, 0);
  original_.clear();
  original_.reserve(static_cast<std::size_t>(n));
  for (int g = 0; g <= groups; ++g) {
    group_start_[static_cast<std::size_t>(g)] = static_cast<int>(original_.size());
    for (int k = 0; k < n; ++k) {
      if (group_of[static_cast<std::size_t>(k)] == g) original_.push_back(order0[static_cast<std::size_t>(k)]);
    }
  }
  position_.assign(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k) position_[static_cast<std::size_t>(original_[static_cast<std::size_t>(k)])] = k;

  // 4. Numeric factorization of P A P^T in the final numbering (no further reordering), as CSC.
  const SparseMatrix B = permuted(A, position_);
  std::vector<int> colptr_(static_cast<std::size_t>(n) + 1, 0), rowidx_;
  std::vector<double> val_;
  if (factorizer == SparseFactorizer::Eigen) {
    Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> llt;
    llt.compute(B);
    require(llt.info() == Eigen::Success, "SparseLLT3: Cholesky factorization failed (matrix of size ", n,
            " not positive definite)");
    const SparseMatrix& L = llt.matrixL().nestedExpression();
    rowidx_.reserve(static_cast<std::size_t>(L.nonZeros()));
    val_.reserve(static_cast<std::size_t>(L.nonZeros()));
    for (int j = 0; j < n; ++j) {
      for (SparseMatrix::InnerIterator it(L, j); it; ++it) {
        rowidx_.push_back(static_cast<int>(it.row()));
        val_.push_back(it.value());
      }
      colptr_[static_cast<std::size_t>(j) + 1] = static_cast<int>(rowidx_.size());
    }
  } else {
#ifdef ANIMKIT_HAVE_CHOLMOD
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;  // solvers never print: failures come back as animkit::Error
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_ll = 1;
    SparseMatrix lower;
    cholmod_sparse view = lower_view(B, lower);
    cholmod_factor* F = cholmod_analyze(&view, &c);
    bool ok = F != nullptr && c.status == CHOLMOD_OK;
    ok = ok && cholmod_factorize(&view, F, &c) && c.status == CHOLMOD_OK && F->minor == F->n;
    ok = ok && cholmod_change_factor(CHOLMOD_REAL, 1, 0, 1, 1, F, &c);
    if (ok) {
      const int* perm = static_cast<const int*>(F->Perm);
      for (int k = 0; k < n; ++k) ok = ok && perm[k] == k;
    }
    if (ok) {
      const int* p = static_cast<const int*>(F->p);
      const int* i = static_cast<const int*>(F->i);
      const double* x = static_cast<const double*>(F->x);
      const int* nz = static_cast<const int*>(F->nz);
      for (int j = 0; j < n; ++j) {
        for (int q = p[j]; q < p[j] + nz[j]; ++q) {
          // Explicit zeros of CHOLMOD's relaxed supernodes are kept: the columns of a supernode
          // then have the same pattern below it, and the solve layout finds its supernodes.
          rowidx_.push_back(i[q]);
          val_.push_back(x[q]);
        }
        colptr_[static_cast<std::size_t>(j) + 1] = static_cast<int>(rowidx_.size());
      }
    }
    if (F != nullptr) cholmod_free_factor(&F, &c);
    cholmod_finish(&c);
    require(ok, "SparseLLT3: CHOLMOD factorization failed (matrix of size ", n, " not positive definite)");
#else
    fail("SparseLLT3: factorizer ", to_string(factorizer), " needs CHOLMOD, which this build lacks");
#endif
  }

  // 5. Checks: diagonal first and sorted rows in every column, positive diagonal.
  const int top = group_start_[static_cast<std::size_t>(groups)];
  for (int j = 0; j < n; ++j) {
    const int b = colptr_[static_cast<std::size_t>(j)], e = colptr_[static_cast<std::size_t>(j) + 1];
    require(b < e && rowidx_[static_cast<std::size_t>(b)] == j && val_[static_cast<std::size_t>(b)] > 0.0,
            "SparseLLT3: factor column ", j, " does not start with a positive diagonal");
    for (int q = b + 1; q < e; ++q) {
      require(rowidx_[static_cast<std::size_t>(q)] > rowidx_[static_cast<std::size_t>(q) - 1],
              "SparseLLT3: factor column ", j, " has unsorted rows");
    }
  }
  nnz_ = std::count_if(val_.begin(), val_.end(), [](double v) { return v != 0.0; });
  top_nnz_ = std::count_if(val_.begin() + colptr_[static_cast<std::size_t>(top)], val_.end(),
                           [](double v) { return v != 0.0; });
  stored_ = static_cast<Eigen::Index>(val_.size());

  // 6. Supernodes: maximal runs of columns j, j+1, ... whose patterns below the run are the same
  // (column j's rows after its diagonal are j+1 and then exactly column j+1's rows below it), at
  // most kMaxWidth wide, never across a group boundary or into the top.
  sn_start_.clear();
  group_sn_.assign(static_cast<std::size_t>(groups) + 1, 0);
  for (int g = 0; g <= groups; ++g) {
    const int c0 = group_start_[static_cast<std::size_t>(g)];
    const int c1 = g < groups ? group_start_[static_cast<std::size_t>(g) + 1] : n;
    group_sn_[static_cast<std::size_t>(g)] = static_cast<int>(sn_start_.size());
    for (int j = c0; j < c1;) {
      sn_start_.push_back(j);
      int k = j + 1;
      while (k < c1 && k - j < kMaxWidth) {
        const int b = colptr_[static_cast<std::size_t>(k) - 1], e = colptr_[static_cast<std::size_t>(k)];
        const int bk = colptr_[static_cast<std::size_t>(k)], ek = colptr_[static_cast<std::size_t>(k) + 1];
        if (e - b != ek - bk + 1 || rowidx_[static_cast<std::size_t>(b) + 1] != k ||
            !std::equal(rowidx_.begin() + b + 1, rowidx_.begin() + e, rowidx_.begin() + bk)) {
          break;
        }
        ++k;
      }
      j = k;
    }
  }
  const int nsn = static_cast<int>(sn_start_.size());
  sn_start_.push_back(n);
  sn_diag_ptr_.assign(static_cast<std::size_t>(nsn) + 1, 0);
  sn_row_ptr_.assign(static_cast<std::size_t>(nsn) + 1, 0);
  sn_below_ptr_.assign(static_cast<std::size_t>(nsn) + 1, 0);
  for (int sn = 0; sn < nsn; ++sn) {
    const int j0 = sn_start_[static_cast<std::size_t>(sn)], m = sn_start_[static_cast<std::size_t>(sn) + 1] - j0;
    const int last = j0 + m - 1;
    const int r = colptr_[static_cast<std::size_t>(last) + 1] - colptr_[static_cast<std::size_t>(last)] - 1;
    sn_diag_ptr_[static_cast<std::size_t>(sn) + 1] = sn_diag_ptr_[static_cast<std::size_t>(sn)] + m * m;
    sn_row_ptr_[static_cast<std::size_t>(sn) + 1] = sn_row_ptr_[static_cast<std::size_t>(sn)] + r;
    sn_below_ptr_[static_cast<std::size_t>(sn) + 1] = sn_below_ptr_[static_cast<std::size_t>(sn)] + static_cast<long>(r) * m;
  }
  sn_diag_.assign(static_cast<std::size_t>(sn_diag_ptr_.back()), 0.0);
  sn_rows_.assign(static_cast<std::size_t>(sn_row_ptr_.back()), 0);
  sn_below_.assign(static_cast<std::size_t>(sn_below_ptr_.back()), 0.0);
  sn_split_.assign(static_cast<std::size_t>(nsn), 0);
  inv_diag_.resize(static_cast<std::size_t>(n));
  for (int sn = 0; sn < nsn; ++sn) {
    const int j0 = sn_start_[static_cast<std::size_t>(sn)], m = sn_start_[static_cast<std::size_t>(sn) + 1] - j0;
    double* D = sn_diag_.data() + sn_diag_ptr_[static_cast<std::size_t>(sn)];
    double* Bl = sn_below_.data() + sn_below_ptr_[static_cast<std::size_t>(sn)];
    int* rows = sn_rows_.data() + sn_row_ptr_[static_cast<std::size_t>(sn)];
    const int r = sn_row_ptr_[static_cast<std::size_t>(sn) + 1] - sn_row_ptr_[static_cast<std::size_t>(sn)];
    for (int k = 0; k < m; ++k) {
      const int j = j0 + k;
      const int b = colptr_[static_cast<std::size_t>(j)];
      inv_diag_[static_cast<std::size_t>(j)] = 1.0 / val_[static_cast<std::size_t>(b)];
      for (int i = k; i < m; ++i) D[i + m * k] = val_[static_cast<std::size_t>(b + i - k)];
      for (int t = 0; t < r; ++t) {
        const auto q = static_cast<std::size_t>(b + m - k + t);
        if (k == 0) rows[t] = rowidx_[q];
        Bl[static_cast<std::ptrdiff_t>(t) * m + k] = val_[q];
      }
    }
    int split = 0;
    while (split < r && rows[split] < top) ++split;
    sn_split_[static_cast<std::size_t>(sn)] = split;
  }
  // Rows of 4 doubles start on 32-byte boundaries (a row never straddles two cache lines).
  work_.assign(4 * static_cast<std::size_t>(n) + 4, 0.0);
  buffer_.assign(4 * static_cast<std::size_t>(groups) * static_cast<std::size_t>(n - top) + 4, 0.0);
  auto aligned = [](std::vector<double>& v) {
    void* p = v.data();
    std::size_t space = v.size() * sizeof(double);
    return static_cast<std::size_t>(static_cast<double*>(std::align(32, sizeof(double), p, space)) - v.data());
  };
  work_offset_ = aligned(work_);
  buffer_offset_ = aligned(buffer_);
}

namespace {

// The triangular-solve kernels work on rows of four doubles (GCC/Clang vector extensions: two
// SSE2 operations each on the baseline x86-64, one AVX operation in the AVX2 clone). Both clones
// do the same IEEE multiplications and additions in the same order (no fused multiply-add: the
// AVX2 target does not enable FMA), so the results do not depend on which one the CPU picks at
// load time. One kernel per direction serves the groups and the top (no per-index-width or
// per-target copies of the loops).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__SANITIZE_ADDRESS__)
#define ANIMKIT_SOLVE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ANIMKIT_SOLVE_CLONES
#endif

typedef double Row4 __attribute__((vector_size(32)));

// Unaligned loads and stores of a row (no function takes or returns a Row4: that would make the
// baseline clone's calling convention depend on AVX).
#define ANIMKIT_LOAD4(r, p) std::memcpy(&(r), (p), sizeof(Row4))
#define ANIMKIT_STORE4(p, r) std::memcpy((p), &(r), sizeof(Row4))

// What the kernels read: the supernodal layout of SparseLLT3 (see its members).
struct Layout {
  const int* sn_start;
  const int* diag_ptr;
  const int* row_ptr;
  const long* below_ptr;
  const int* rows;
  const int* split;
  const double* diag;
  const double* below;
  const double* inv_diag;
};

// Forward substitution over supernodes s0..s1-1 (w n by 4). Supernode of columns j0..j0+m-1, below
// rows R (r of them), diagonal block D (m by m, column-major), below block B (r by m, row-major):
//   for k: z_k = w_{j0+k} / L(j0+k, j0+k); w_{j0+i} -= D(i, k) z_k for i > k;
//   for each row R_t: w_{R_t} -= sum_k B(t, k) z_k (k increasing),
// the rows R_t >= top into buf (rows top.. of a #top by 4 array) when buf is given. Every row
// receives its updates in increasing column order, as in the column-by-column substitution.
ANIMKIT_SOLVE_CLONES
void forward_supernodes(int s0, int s1, int top, const Layout& L, double* w, double* buf) {
  for (int sn = s0; sn < s1; ++sn) {
    const int j0 = L.sn_start[sn], m = L.sn_start[sn + 1] - j0;
    const double* D = L.diag + L.diag_ptr[sn];
    double* wj = w + 4 * static_cast<std::ptrdiff_t>(j0);
    for (int k = 0; k < m; ++k) {
      Row4 z;
      ANIMKIT_LOAD4(z, wj + 4 * k);
      z *= L.inv_diag[j0 + k];
      ANIMKIT_STORE4(wj + 4 * k, z);
      const double* Dk = D + static_cast<std::ptrdiff_t>(m) * k;
      for (int i = k + 1; i < m; ++i) {
        Row4 t;
        ANIMKIT_LOAD4(t, wj + 4 * i);
        t -= Dk[i] * z;
        ANIMKIT_STORE4(wj + 4 * i, t);
      }
    }
    const int* rows = L.rows + L.row_ptr[sn];
    const int r = L.row_ptr[sn + 1] - L.row_ptr[sn];
    const int split = buf != nullptr ? L.split[sn] : r;
    const double* B = L.below + L.below_ptr[sn];
    for (int t = 0; t < r; ++t) {
      double* target = t < split ? w + 4 * static_cast<std::ptrdiff_t>(rows[t])
                                 : buf + 4 * static_cast<std::ptrdiff_t>(rows[t] - top);
      const double* Bt = B + static_cast<std::ptrdiff_t>(t) * m;
      Row4 acc, z;
      ANIMKIT_LOAD4(acc, target);
      for (int k = 0; k < m; ++k) {
        ANIMKIT_LOAD4(z, wj + 4 * k);
        acc -= Bt[k] * z;
      }
      ANIMKIT_STORE4(target, acc);
    }
  }
}

// Backward substitution over supernodes s1-1 down to s0: first the below rows' sums
// s_k = sum_t B(t, k) w_{R_t} (t increasing, one pass over the rows), then for k = m-1 down to 0:
// w_{j0+k} = (w_{j0+k} - (s_k + sum_{i > k} D(i, k) w_{j0+i})) / L(j0+k, j0+k).
ANIMKIT_SOLVE_CLONES
void backward_supernodes(int s0, int s1, const Layout& L, double* w) {
  Row4 sum[kMaxWidth];
  for (int sn = s1 - 1; sn >= s0; --sn) {
    const int j0 = L.sn_start[sn], m = L.sn_start[sn + 1] - j0;
    const int* rows = L.rows + L.row_ptr[sn];
    const int r = L.row_ptr[sn + 1] - L.row_ptr[sn];
    const double* B = L.below + L.below_ptr[sn];
    for (int k = 0; k < m; ++k) sum[k] = Row4{0.0, 0.0, 0.0, 0.0};
    for (int t = 0; t < r; ++t) {
      Row4 x;
      ANIMKIT_LOAD4(x, w + 4 * static_cast<std::ptrdiff_t>(rows[t]));
      const double* Bt = B + static_cast<std::ptrdiff_t>(t) * m;
      for (int k = 0; k < m; ++k) sum[k] += Bt[k] * x;
    }
    const double* D = L.diag + L.diag_ptr[sn];
    double* wj = w + 4 * static_cast<std::ptrdiff_t>(j0);
    for (int k = m - 1; k >= 0; --k) {
      const double* Dk = D + static_cast<std::ptrdiff_t>(m) * k;
      Row4 acc = sum[k], x;
      for (int i = k + 1; i < m; ++i) {
        ANIMKIT_LOAD4(x, wj + 4 * i);
        acc += Dk[i] * x;
      }
      ANIMKIT_LOAD4(x, wj + 4 * k);
      x = (x - acc) * L.inv_diag[j0 + k];
      ANIMKIT_STORE4(wj + 4 * k, x);
    }
  }
}

}  // namespace

void SparseLLT3::forward() {
  const int groups = num_groups();
  const int top = group_start_[static_cast<std::size_t>(groups)];
  const int ntop = n_ - top;
  double* w = work_.data() + work_offset_;
  const Layout L{sn_start_.data(), sn_diag_ptr_.data(), sn_row_ptr_.data(), sn_below_ptr_.data(), sn_rows_.data(),
                 sn_split_.data(),  sn_diag_.data(),     sn_below_.data(),   inv_diag_.data()};
#pragma omp parallel for schedule(static, 1) if (n_ >= kParallelMin && groups > 1)
  for (int g = 0; g < groups; ++g) {
    double* buf = buffer_.data() + buffer_offset_ + 4 * static_cast<std::size_t>(g) * static_cast<std::size_t>(ntop);
    std::fill(buf, buf + 4 * static_cast<std::ptrdiff_t>(ntop), 0.0);
    forward_supernodes(group_sn_[static_cast<std::size_t>(g)], group_sn_[static_cast<std::size_t>(g) + 1], top, L, w,
                       buf);
  }
  for (int g = 0; g < groups && ntop > 0; ++g) {
    const double* buf = buffer_.data() + buffer_offset_ + 4 * static_cast<std::size_t>(g) * static_cast<std::size_t>(ntop);
    double* wt = w + 4 * static_cast<std::ptrdiff_t>(top);
    for (int k = 0; k < 4 * ntop; ++k) wt[k] += buf[k];
  }
  forward_supernodes(group_sn_[static_cast<std::size_t>(groups)], static_cast<int>(sn_start_.size()) - 1, top, L, w,
                     nullptr);
}

void SparseLLT3::backward() {
  const int groups = num_groups();
  double* w = work_.data() + work_offset_;
  const Layout L{sn_start_.data(), sn_diag_ptr_.data(), sn_row_ptr_.data(), sn_below_ptr_.data(), sn_rows_.data(),
                 sn_split_.data(),  sn_diag_.data(),     sn_below_.data(),   inv_diag_.data()};
  backward_supernodes(group_sn_[static_cast<std::size_t>(groups)], static_cast<int>(sn_start_.size()) - 1, L, w);
#pragma omp parallel for schedule(static, 1) if (n_ >= kParallelMin && groups > 1)
  for (int g = 0; g < groups; ++g) {
    backward_supernodes(group_sn_[static_cast<std::size_t>(g)], group_sn_[static_cast<std::size_t>(g) + 1], L, w);
  }
}

void SparseLLT3::solve(const double* b, double* x) {
  double* w = work_.data() + work_offset_;
  for (int i = 0; i < n_; ++i) {
    double* wk = w + 4 * static_cast<std::ptrdiff_t>(position_[static_cast<std::size_t>(i)]);
    wk[0] = b[3 * i];
    wk[1] = b[3 * i + 1];
    wk[2] = b[3 * i + 2];
    wk[3] = 0.0;
  }
  forward();
  backward();
  for (int i = 0; i < n_; ++i) {
    const double* wk = w + 4 * static_cast<std::ptrdiff_t>(position_[static_cast<std::size_t>(i)]);
    x[3 * i] = wk[0];
    x[3 * i + 1] = wk[1];
    x[3 * i + 2] = wk[2];
  }
}

}  // namespace animkit::cloth
