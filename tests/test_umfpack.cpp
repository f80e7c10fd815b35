// The general sparse matrix (linalg/SparseMatrix) and the non-symmetric direct solver
// (solvers/UmfpackSolver), against Eigen's dense LU on the same systems, hand-computed
// asymmetries, and systems built singular.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solvers/UmfpackSolver.hpp"

namespace bdem {
namespace {

// A random non-symmetric sparse matrix, a few entries a column, its diagonal strong enough to
// keep it well conditioned; and the same matrix dense.
SparseMatrix random_matrix(long n, unsigned seed, Eigen::MatrixXd& dense) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> v(-1, 1);
  std::uniform_int_distribution<long> at(0, n - 1);
  std::vector<long> row, col;
  std::vector<double> val;
  dense = Eigen::MatrixXd::Zero(n, n);
  for (long c = 0; c < n; ++c) {
    row.push_back(c), col.push_back(c), val.push_back(8 + v(rng));
    for (int k = 0; k < 4; ++k)
      row.push_back(at(rng)), col.push_back(c), val.push_back(v(rng));
  }
  for (std::size_t k = 0; k < row.size(); ++k)
    dense(row[k], col[k]) += val[k];
  return SparseMatrix::from_triplets(n, row, col, val);
}

TEST(Umfpack, SolvesANonSymmetricSystemAsDenseLuDoes) {
  Eigen::MatrixXd D;
  const SparseMatrix A = random_matrix(300, 3, D);
  EXPECT_GT(A.asymmetry(), 0.1);
  std::vector<double> b(300);
  for (std::size_t i = 0; i < b.size(); ++i)
    b[i] = std::sin(0.1 * static_cast<double>(i));
  UmfpackSolver s;
  s.factor(A);
  const std::vector<double> x = s.solve(b);
  const Eigen::VectorXd want =
      D.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), 300));
  for (long i = 0; i < 300; ++i)
    EXPECT_NEAR(x[i], want[i], 1e-12 * want.lpNorm<Eigen::Infinity>()) << i;
  EXPECT_LE(s.stats().residual, 1e-14);
  // UMFPACK's estimate is min |U_ii| / max |U_ii|: crude, but far from the refusal's 1e-14.
  EXPECT_GT(s.rcond(), 1e-5);
  EXPECT_GT(s.stats().factor_nnz, 300);
}

TEST(Umfpack, NewValuesOnThePatternReuseTheAnalysis) {
  Eigen::MatrixXd D;
  SparseMatrix A = random_matrix(50, 5, D);
  UmfpackSolver s;
  s.factor(A);
  for (double& v : A.values)
    v *= 2;
  s.factor(A);
  EXPECT_EQ(s.stats().analyses, 1);
  const std::vector<double> x = s.solve(std::vector<double>(50, 1.0));
  const Eigen::VectorXd want = (2 * D).partialPivLu().solve(Eigen::VectorXd::Ones(50));
  for (long i = 0; i < 50; ++i)
    EXPECT_NEAR(x[i], want[i], 1e-12) << i;
  s.factor(random_matrix(50, 6, D)); // another pattern: analysed again
  EXPECT_EQ(s.stats().analyses, 2);
}

TEST(Umfpack, SymmetricMatrixExpandsToBothTriangles) {
  // [4 1 0; 1 3 2; 0 2 5] from its lower triangle.
  SymmetricMatrix L;
  L.n = 3;
  L.colptr = {0, 2, 4, 5};
  L.rowind = {0, 1, 1, 2, 2};
  L.values = {4, 1, 3, 2, 5};
  const SparseMatrix A = SparseMatrix::from_symmetric(L);
  EXPECT_EQ(A.nnz(), 7);
  EXPECT_EQ(A.asymmetry(), 0.0);
  const std::vector<double> y = A.multiply({1, 2, 3});
  EXPECT_EQ(y, (std::vector<double>{6, 13, 19}));
  EXPECT_EQ(y, L.multiply({1, 2, 3}));
}

TEST(Umfpack, TripletsSumRepeatsAndRefuseBadEntries) {
  // [[1 2] [0 1]] with its 2 written as 1.5 + 0.5: ||A - A^T||_F / ||A||_F = sqrt(8 / 6).
  const SparseMatrix A =
      SparseMatrix::from_triplets(2, {0, 0, 0, 1}, {0, 1, 1, 1}, {1, 1.5, 0.5, 1});
  EXPECT_EQ(A.nnz(), 3);
  EXPECT_NEAR(A.asymmetry(), std::sqrt(8.0 / 6.0), 1e-15);
  try {
    SparseMatrix::from_triplets(2, {0, 2}, {0, 1}, {1, 1});
    ADD_FAILURE() << "an entry outside the matrix was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(2, 1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SparseMatrix::from_triplets(2, {0}, {0}, {NAN}), std::invalid_argument);
  EXPECT_THROW(SparseMatrix::from_triplets(2, {0}, {0, 1}, {1}), std::invalid_argument);
}

TEST(Umfpack, SingularSystemsAreRefused) {
  UmfpackSolver s;
  // A zero column: exactly singular.
  const SparseMatrix zero_column = SparseMatrix::from_triplets(3, {0, 1, 2}, {0, 0, 2}, {1, 1, 1});
  EXPECT_THROW(s.factor(zero_column), SingularSystem);
  EXPECT_THROW(s.solve({1, 1, 1}), std::logic_error); // no factor to solve with
  // Column 2 = column 0 + column 1 up to round-off: numerically singular.
  const double e = 1e-17;
  const SparseMatrix dependent = SparseMatrix::from_triplets(
      3, {0, 1, 1, 2, 0, 1, 2}, {0, 0, 1, 1, 2, 2, 2}, {1, 2, 3, 1, 1, 5, 1 + e});
  try {
    s.factor(dependent);
    ADD_FAILURE() << "a singular matrix was factored";
  } catch (const SingularSystem& err) {
    EXPECT_NE(std::string(err.what()).find("singular"), std::string::npos) << err.what();
  }
  EXPECT_THROW(s.factor(SparseMatrix{}), std::invalid_argument);
}

} // namespace
} // namespace bdem
