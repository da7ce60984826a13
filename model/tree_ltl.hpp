#pragma once
/// \file
/// Sparse factorisation of the joint-space mass matrix of a kinematic tree,
/// M = Lᵀ L (Featherstone, "Efficient factorization of the joint-space
/// inertia matrix for branched kinematic trees", IJRR 24(6), 2005; RBDA
/// §6.5, Tables 6.3 and 6.4).
///
/// M_ij is non-zero only when DoF j is an ancestor of i or i itself (crba.hpp),
/// and factorising from the leaves towards the root keeps exactly that
/// pattern in L ("branch-induced sparsity": no fill-in). The factorisation
/// costs Σ_i d_i² / 2 and one solve 2 Σ_i d_i multiply-adds per right-hand
/// side (d_i = the number of ancestors of DoF i), against n³/3 and n² for a
/// dense Cholesky factor.
///
/// The solves work on whole rows of a row-major right-hand side B (one row
/// per DoF, any number of columns). Each row of the result is gathered from
/// the rows it depends on (its ancestors, or with depth-first numbering its
/// subtree) eight columns at a time in registers and stored once: the
/// scattered form of RBDA Table 6.4 (one load and store of the target row per
/// ancestor) was bound by those stores.

#include <vector>

#include "model/structure.hpp"

namespace bodytwin {

/// The factor of one mass matrix, stored by rows of L: for DoF k its
/// ancestors λ(k), λ(λ(k)), … and the entries L_k,ancestor in the same order.
template <typename S>
struct TreeLtlTpl {
  /// `parent_dofs`: the DoF parent array λ of the model (ModelTpl::parent, −1 for a root DoF, λ(i) < i).
  explicit TreeLtlTpl(const std::vector<int>& parent_dofs)
      : parent(parent_dofs), subtree_end(detail::contiguous_subtree_ends(parent_dofs)) {
    const int n = int(parent.size());
    depth.assign(n, 0);
    for (int k = 0; k < n; ++k) {
      first.push_back(int(ancestors.size()));
      for (int i = parent[k]; i >= 0; i = parent[i]) ancestors.push_back(i);
      depth[k] = int(ancestors.size()) - first[k];
    }
    l.assign(ancestors.size(), S(0));
    diag.assign(n, S(0));
    if (!subtree_end.empty()) {
      for (int i = 0; i < n; ++i) {
        column_first.push_back(int(column.size()));
        column.resize(column.size() + size_t(subtree_end[i] - i - 1));
      }
    }
  }
  std::vector<int> parent;
  std::vector<int> subtree_end;  ///< as DataTpl::subtree_end (empty: not depth-first)
  std::vector<int> depth;        ///< number of ancestors d_k
  std::vector<int> first;        ///< start of k's entries in `ancestors` and `l`
  std::vector<int> ancestors;    ///< λ(k), λ(λ(k)), … for every k in turn
  std::vector<S> l;              ///< L_k,ancestor in the order of `ancestors`
  std::vector<S> diag;           ///< L_kk
  /// Depth-first numbering only: L_ki for k = i+1 … subtree_end[i]−1 (i's
  /// column below the diagonal, all of it non-zero pattern), from column_first[i].
  std::vector<S> column;
  std::vector<int> column_first;

  /// L_ki for i an ancestor of k.
  const S& at(int k, int i) const { return l[first[k] + depth[k] - 1 - depth[i]]; }
};
using TreeLtl = TreeLtlTpl<double>;

/// Factorises M = Lᵀ L (RBDA Table 6.3), reading only the entries of M's lower
/// triangle in the tree's pattern. \return false when M is not positive
/// definite (a pivot ≤ 0 or not finite); the factor is then unusable.
template <typename S>
bool tree_ltl_factor(const MatX<S>& M, TreeLtlTpl<S>& f) {
  using std::sqrt;
  const int n = int(f.parent.size());
  for (int k = 0; k < n; ++k) {
    f.diag[k] = M(k, k);
    for (int t = 0; t < f.depth[k]; ++t) f.l[f.first[k] + t] = M(k, f.ancestors[f.first[k] + t]);
  }
  for (int k = n - 1; k >= 0; --k) {
    if (!(f.diag[k] > S(0))) return false;  // also catches NaN
    f.diag[k] = sqrt(f.diag[k]);
    const int d = f.depth[k];
    S* lk = f.l.data() + f.first[k];
    const int* ak = f.ancestors.data() + f.first[k];
    for (int t = 0; t < d; ++t) lk[t] /= f.diag[k];
    // M_ij −= L_ki L_kj for i, j ancestors of k; i's own ancestors are ak[t1+1 ..].
    for (int t1 = 0; t1 < d; ++t1) {
      const int i = ak[t1];
      f.diag[i] -= lk[t1] * lk[t1];
      S* li = f.l.data() + f.first[i];
      for (int t2 = t1 + 1; t2 < d; ++t2) li[t2 - t1 - 1] -= lk[t1] * lk[t2];
    }
  }
  for (int i = 0; i < int(f.column_first.size()); ++i)
    for (int k = i + 1; k < f.subtree_end[i]; ++k) f.column[f.column_first[i] + k - i - 1] = f.at(k, i);
  return true;
}

/// What a block of n columns of a right-hand side holds, so that the first
/// half-solve can skip the entries that stay zero there (depth-first
/// numbering only; otherwise every block is solved as General).
enum class TreeBlock {
  General,      ///< anything
  Identity,     ///< the identity matrix (M⁻¹ wanted): row k of L⁻ᵀ1 is non-zero only in [k, subtree_end[k])
  TreePattern,  ///< non-zero only where M is (ancestors and descendants, e.g. ∂ID/∂q): row k of L⁻ᵀB in [0,
                ///< subtree_end[k])
};

namespace detail {

/// Columns [c0, c1) of row `out` of B ← (B_out − Σ l · B_row) / pivot over the
/// (row, l) pairs that `for_each_term(visit)` visits.
template <typename S, typename Terms>
void gather_row(RowMatX<S>& B, int out, int c0, int c1, const S& pivot, const Terms& for_each_term) {
  constexpr int W = 8;
  const S inv = S(1) / pivot;
  int c = c0;
  for (; c + W <= c1; c += W) {
    Eigen::Matrix<S, 1, W> acc = B.row(out).template segment<W>(c);
    for_each_term([&](int row, const S& l) { acc -= l * B.row(row).template segment<W>(c); });
    B.row(out).template segment<W>(c) = acc * inv;
  }
  for (; c < c1; ++c) {
    S acc = B(out, c);
    for_each_term([&](int row, const S& l) { acc -= l * B(row, c); });
    B(out, c) = acc * inv;
  }
}

}  // namespace detail

/// B ← M⁻¹ B for the factor of tree_ltl_factor (RBDA Table 6.4: B ← L⁻ᵀ B,
/// then B ← L⁻¹ B). B is row-major with one row per DoF; `blocks` describes
/// its columns n at a time (empty: all General; columns past the described
/// blocks are General).
template <typename S>
void tree_ltl_solve_in_place(const TreeLtlTpl<S>& f, RowMatX<S>& B, const std::vector<TreeBlock>& blocks = {}) {
  const int n = int(f.parent.size()), m = int(B.cols());
  if (!f.subtree_end.empty()) {
    // B ← L⁻ᵀ B gathered: y_i = (b_i − Σ_{k in i's subtree, k ≠ i} L_ki y_k) / L_ii.
    for (int i = n - 1; i >= 0; --i) {
      const int end = f.subtree_end[i];
      const S* column = f.column.data() + f.column_first[i];
      const auto subtree = [&](auto&& visit) {
        for (int k = i + 1; k < end; ++k) visit(k, column[k - i - 1]);
      };
      int c = 0;
      for (const TreeBlock b : blocks) {
        const int c0 = b == TreeBlock::Identity ? c + i : c;
        const int c1 = b == TreeBlock::General ? c + n : c + end;
        detail::gather_row<S>(B, i, c0, c1, f.diag[i], subtree);
        c += n;
      }
      detail::gather_row<S>(B, i, c, m, f.diag[i], subtree);
    }
  } else {
    for (int k = n - 1; k >= 0; --k) {  // B ← L⁻ᵀ B scattered (RBDA Table 6.4)
      B.row(k) /= f.diag[k];
      for (int t = 0; t < f.depth[k]; ++t) B.row(f.ancestors[f.first[k] + t]) -= f.l[f.first[k] + t] * B.row(k);
    }
  }
  // B ← L⁻¹ B: x_k = (y_k − Σ_{i ancestor of k} L_ki x_i) / L_kk. An identity
  // block becomes M⁻¹, which is symmetric: row k needs only columns ≥ k
  // (they read the ancestors' rows there only), the rest is mirrored.
  for (int k = 0; k < n; ++k) {
    const auto ancestors = [&](auto&& visit) {
      for (int t = 0; t < f.depth[k]; ++t) visit(f.ancestors[f.first[k] + t], f.l[f.first[k] + t]);
    };
    int c = 0;
    for (const TreeBlock b : blocks) {
      detail::gather_row<S>(B, k, b == TreeBlock::Identity ? c + k : c, c + n, f.diag[k], ancestors);
      c += n;
    }
    detail::gather_row<S>(B, k, c, m, f.diag[k], ancestors);
  }
  for (size_t b = 0; b < blocks.size(); ++b)
    if (blocks[b] == TreeBlock::Identity)
      for (int k = 1; k < n; ++k)
        for (int c = 0; c < k; ++c) B(k, int(b) * n + c) = B(c, int(b) * n + k);
}

}  // namespace bodytwin
