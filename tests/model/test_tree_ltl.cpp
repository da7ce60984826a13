// The tree-sparse LᵀL factor of the mass matrix against a dense Cholesky
// factor: the same M, the same solves, no fill-in outside the tree pattern.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>

#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "model/tree_ltl.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

using test::random_q;
using test::random_vector;
using test::relative_error;

bool ancestor_or_self(const std::vector<int>& parent, int j, int i) {
  for (int k = i; k >= 0; k = parent[k])
    if (k == j) return true;
  return false;
}

/// A tree whose numbering is not depth-first: subtrees are not index ranges.
Model interleaved_tree() {
  Model m;
  const int parents[] = {-1, 0, 0, 1, 2, 3, 4};
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d axis = i % 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(1, 0, 1).normalized();
    m.add_body(parents[i], Transform<double>::from_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0, -0.3)),
               JointType::Revolute, axis,
               SpatialInertia<double>::from_com(1.0 + 0.1 * i, Eigen::Vector3d(0, 0, -0.15),
                                                Eigen::Matrix3d(Eigen::Vector3d(0.02, 0.03, 0.01).asDiagonal())),
               "b" + std::to_string(i), "j" + std::to_string(i));
  }
  return m;
}

/// Factor and solves of M(q) against Eigen's dense LLT: the sparse L (no room
/// for fill-in) gives LᵀL = M, and M⁻¹[1 | P | B] is the same to rounding for
/// P with the tree pattern and B anything, with and without the blocks' hints.
void expect_same_as_dense(const Model& m, std::mt19937& rng) {
  Data d(m);
  const int n = m.nv();
  const Eigen::MatrixXd M = crba(m, d, random_q(m, rng));
  TreeLtl f(m.parent);
  ASSERT_TRUE(tree_ltl_factor(M, f));
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    L(k, k) = f.diag[k];
    for (int i = m.parent[k]; i >= 0; i = m.parent[i]) L(k, i) = f.at(k, i);
  }
  EXPECT_LT(relative_error(L.transpose() * L, M), 1e-14);
  Eigen::MatrixXd P = random_vector(n * n, rng).reshaped(n, n), B = random_vector(n * n, rng).reshaped(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!ancestor_or_self(m.parent, j, i) && !ancestor_or_self(m.parent, i, j)) P(i, j) = 0.0;
  Eigen::MatrixXd given(n, 3 * n);
  given << Eigen::MatrixXd::Identity(n, n), P, B;
  const Eigen::MatrixXd expected = M.llt().solve(given);
  RowMatX<double> rhs = given;
  tree_ltl_solve_in_place(f, rhs, {TreeBlock::Identity, TreeBlock::TreePattern, TreeBlock::General});
  EXPECT_LT(relative_error(rhs, expected), 1e-12) << "with the blocks' hints";
  rhs = given;
  tree_ltl_solve_in_place(f, rhs);
  EXPECT_LT(relative_error(rhs, expected), 1e-12) << "every column general";
}

TEST(TreeLtl, FactorAndSolvesMatchADenseCholesky) {
  std::mt19937 rng(3);
  expect_same_as_dense(fullbody_template(), rng);
  const Model interleaved = interleaved_tree();
  ASSERT_TRUE(TreeLtl(interleaved.parent).subtree_end.empty());
  expect_same_as_dense(interleaved, rng);
}

TEST(TreeLtl, AMatrixThatIsNotPositiveDefiniteIsRefused) {
  const Model m = fullbody_template();
  Data d(m);
  std::mt19937 rng(5);
  Eigen::MatrixXd M = crba(m, d, random_q(m, rng));
  TreeLtl f(m.parent);
  M(20, 20) = -1.0;
  EXPECT_FALSE(tree_ltl_factor(M, f));
  M(20, 20) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(tree_ltl_factor(M, f));
}

}  // namespace
}  // namespace bodytwin
