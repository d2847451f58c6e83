// The sparsity-pattern builder, the CSC matrix and the finite-difference Jacobian checker.

#include "core/jacobian_check.hpp"
#include "core/sparsity_pattern.hpp"
#include "support/bratu.hpp"

#include <gtest/gtest.h>

namespace opshock {
namespace {

TEST(SparsityPattern, MergesDuplicatesAndSortsRows) {
  SparsityPatternBuilder b(3, 3);
  b.add(2, 0);
  b.add(0, 0);
  b.add(2, 0);
  b.add_block(0, 2, 1, 2);
  b.add_diagonal(0, 3);
  const CscMatrix a = b.build();
  EXPECT_EQ(a.col_ptr, (std::vector<int>{0, 2, 4, 7}));
  EXPECT_EQ(a.row_index, (std::vector<int>{0, 2, 0, 1, 0, 1, 2}));
  EXPECT_EQ(a.nnz(), 7);
  EXPECT_EQ(a.slot(2, 0), 1);
  EXPECT_EQ(a.slot(1, 0), -1);
  EXPECT_EQ(a.slot(2, 2), 6);
  EXPECT_EQ(a.slot(3, 0), -1);
}

TEST(SparsityPattern, RejectsEntriesOutsideTheMatrix) {
  SparsityPatternBuilder b(2, 2);
  EXPECT_THROW(b.add(2, 0), std::out_of_range);
  EXPECT_THROW(b.add(0, -1), std::out_of_range);
}

TEST(CscMatrix, MultiplyMatchesDense) {
  SparsityPatternBuilder b(3, 3);
  b.add_block(0, 3, 0, 3);
  CscMatrix a = b.build();
  for (int k = 0; k < a.nnz(); ++k) a.values[k] = 1.0 + k;
  const Eigen::Vector3d x(1.0, -2.0, 0.5);
  EXPECT_LT((a.multiply(x) - a.to_dense() * x).norm(), 1e-14);
  EXPECT_DOUBLE_EQ(a.to_dense()(1, 2), 8.0);  // column 2 starts at slot 6: rows 0,1,2 -> 7,8,9
}

TEST(JacobianCheck, PassesAnExactJacobian) {
  test_support::BratuSystem bratu(2, 6, 3.0, 1.0);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(bratu.size(), 0.1, 0.9);
  const JacobianCheckResult res = check_jacobian(bratu, u);
  EXPECT_TRUE(res.passed()) << res.report();
  EXPECT_EQ(res.entries_checked, 36 + 2 * 2 * 6 * 5);
}

// A system whose analytic Jacobian has a wrong entry and one coupling missing from the
// pattern: the checker must catch both.
class BrokenSystem final : public NonlinearSystem {
 public:
  int size() const override { return 2; }
  void declare_pattern(SparsityPatternBuilder& p) const override {
    p.add(0, 0);
    p.add(1, 1);
  }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r, CscMatrix* j) const override {
    r[0] = x[0] * x[0];
    r[1] = x[1] + x[0] * x[1];  // depends on x[0]: (1, 0) is missing from the pattern
    if (j) {
      j->values[static_cast<std::size_t>(j->slot(0, 0))] = 2.0 * x[0] * 1.001;  // 0.1% off
      j->values[static_cast<std::size_t>(j->slot(1, 1))] = 1.0 + x[0];
    }
  }
};

TEST(JacobianCheck, CatchesAWrongEntryAndAMissingCoupling) {
  BrokenSystem broken;
  const JacobianCheckResult res = check_jacobian(broken, Eigen::Vector2d(1.5, 2.0));
  EXPECT_FALSE(res.passed());
  EXPECT_EQ(res.worst_row, 0);
  EXPECT_EQ(res.worst_col, 0);
  EXPECT_GT(res.max_error, 1.0);
  EXPECT_EQ(res.missing_from_pattern, 1);
}

}  // namespace
}  // namespace opshock
