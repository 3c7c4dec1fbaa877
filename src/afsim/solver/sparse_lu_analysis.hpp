#pragma once
// The symbolic analysis behind the sparse Newton matrices (sparse_newton_matrix.hpp at run
// time, static_sparse_newton_matrix.hpp at compile time): for the sparsity pattern of
// A = diag I - J (bit masks per row, the diagonal included), an elimination order with short
// dependency chains and the operation lists of Gaussian elimination with diagonal pivots in
// that order (L's rows per step, U's columns, A's entries to gather from J, the fill-in).
// constexpr, so that a pattern known when compiling is analysed by the compiler.
//
// - The elimination order: maximal independent sets of the graph of A + A^T (without the
//   diagonal), each taken greedily by increasing degree in the graph left by the eliminations
//   before it (the "multiple elimination" of multiple minimum degree, J. W. H. Liu,
//   "Modification of the minimum-degree algorithm by multiple elimination", ACM TOMS 11 (1985)
//   141-153). The nodes of one set do not depend on each other, so the elimination tree is
//   about as high as the number of sets: for the circulation's loop of compartments 4.7 levels
//   in L and in U instead of 12 in the natural order (mean over a 75 bpm run), with less
//   fill-in (30 and 28 entries instead of 36 and 36), which shortens the dependency chains of
//   the triangular solves and of the factorisation.
// - Symbolic Gaussian elimination of P A P^T in that order: column k's rows below k, row k's
//   columns right of k, fill-in added.
// Offsets are into an N x N column-major array in the elimination order.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace afsim {

template <std::size_t N>
struct SymbolicLu {
  static_assert(N > 0 && N <= 64, "one 64-bit mask per row");
  using Mask = std::uint64_t;
  using StateIndex = std::uint8_t;
  using Offset = std::uint16_t;
  static constexpr std::size_t kStrict = N * (N - 1) / 2;

  std::array<StateIndex, N> order{};  ///< order[k]: the state eliminated at step k
  // Elimination step k: L's rows l_rows[l_begin[k] .. l_begin[k + 1]), U's columns
  // u_col[u_begin[k] ..) at offsets u_offset (j N + k).
  std::array<StateIndex, kStrict + 1> l_rows{};
  std::array<StateIndex, kStrict + 1> u_col{};
  std::array<Offset, kStrict + 1> u_offset{};
  std::array<Offset, N + 1> l_begin{};
  std::array<Offset, N + 1> u_begin{};
  // L by rows for the forward solve: row i's entries l_row_col (k < i) at l_row_offset (k N + i).
  std::array<StateIndex, kStrict + 1> l_row_col{};
  std::array<Offset, kStrict + 1> l_row_offset{};
  std::array<Offset, N + 1> l_row_begin{};
  // A's off-diagonal entries: a[gather_a[e]] = -J[gather_j[e]]; the fill-in a[fill[e]] = 0.
  std::array<Offset, N * N> gather_a{};
  std::array<Offset, N * N> gather_j{};
  std::array<Offset, N * N> fill{};
  std::size_t gather_count = 0, fill_count = 0;
};

namespace sparse_lu_detail {
constexpr std::size_t lowest(std::uint64_t m) {
  return static_cast<std::size_t>(std::countr_zero(m));
}
}  // namespace sparse_lu_detail

/// The elimination order of the pattern `rows` (see the top of the file).
template <std::size_t N>
constexpr std::array<std::uint8_t, N> elimination_order(const std::array<std::uint64_t, N>& rows) {
  using Mask = std::uint64_t;
  using StateIndex = std::uint8_t;
  using sparse_lu_detail::lowest;
  std::array<Mask, N> g{};
  for (std::size_t i = 0; i < N; ++i)
    for (Mask c = rows[i] & ~(Mask{1} << i); c != 0; c &= c - 1) {
      const std::size_t j = lowest(c);
      g[i] |= Mask{1} << j;
      g[j] |= Mask{1} << i;
    }
  std::array<StateIndex, N> order{};
  std::size_t n = 0;
  Mask left = N == 64 ? ~Mask{0} : (Mask{1} << N) - 1;
  while (left != 0) {
    std::array<std::pair<int, StateIndex>, N> by_degree{};
    std::size_t m = 0;
    for (Mask r = left; r != 0; r &= r - 1) {
      const std::size_t i = lowest(r);
      by_degree[m++] = {std::popcount(g[i] & left), static_cast<StateIndex>(i)};
    }
    std::sort(by_degree.begin(), by_degree.begin() + static_cast<std::ptrdiff_t>(m));
    Mask chosen = 0, blocked = 0;
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t i = by_degree[q].second;
      if ((blocked >> i) & 1u) continue;
      chosen |= Mask{1} << i;
      blocked |= g[i] | (Mask{1} << i);
    }
    for (Mask r = chosen; r != 0; r &= r - 1) {  // eliminate: the neighbours become a clique
      const std::size_t i = lowest(r);
      order[n++] = static_cast<StateIndex>(i);
      const Mask nb = g[i] & left & ~(Mask{1} << i);
      for (Mask c = nb; c != 0; c &= c - 1) g[lowest(c)] |= nb & ~(Mask{1} << lowest(c));
      left &= ~(Mask{1} << i);
    }
  }
  return order;
}

/// Symbolic elimination of the pattern `rows` (row i: bit j set where A_ij may be non-zero;
/// the diagonal is added) in its elimination order: the operation lists.
template <std::size_t N>
constexpr SymbolicLu<N> analyse_sparsity(std::array<std::uint64_t, N> rows) {
  using S = SymbolicLu<N>;
  using Mask = typename S::Mask;
  using StateIndex = typename S::StateIndex;
  using Offset = typename S::Offset;
  using sparse_lu_detail::lowest;
  for (std::size_t i = 0; i < N; ++i) rows[i] |= Mask{1} << i;
  S s;
  s.order = elimination_order<N>(rows);
  std::array<StateIndex, N> position{};  // old index -> place in the order
  for (std::size_t k = 0; k < N; ++k) position[s.order[k]] = static_cast<StateIndex>(k);
  std::array<Mask, N> row{}, col{};  // A's pattern in the elimination order
  for (std::size_t i = 0; i < N; ++i)
    for (Mask c = rows[s.order[i]]; c != 0; c &= c - 1) {
      const std::size_t j = position[lowest(c)];
      row[i] |= Mask{1} << j;
      col[j] |= Mask{1} << i;
    }
  const std::array<Mask, N> a_col = col;  // A's own pattern, by columns
  std::size_t nl = 0, nu = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const Mask after_k = ~((Mask{2} << k) - 1);
    const Mask l_rows = col[k] & after_k, u_cols = row[k] & after_k;
    s.l_begin[k] = static_cast<Offset>(nl);
    for (Mask r = l_rows; r != 0; r &= r - 1) s.l_rows[nl++] = static_cast<StateIndex>(lowest(r));
    s.u_begin[k] = static_cast<Offset>(nu);
    for (Mask c = u_cols; c != 0; c &= c - 1) {
      const std::size_t j = lowest(c);
      s.u_col[nu] = static_cast<StateIndex>(j);
      s.u_offset[nu++] = static_cast<Offset>(j * N + k);
      col[j] |= l_rows;
    }
    for (Mask r = l_rows; r != 0; r &= r - 1) row[lowest(r)] |= u_cols;
  }
  s.l_begin[N] = static_cast<Offset>(nl);
  s.u_begin[N] = static_cast<Offset>(nu);
  std::size_t ng = 0, nf = 0;
  for (std::size_t j = 0; j < N; ++j) {
    for (Mask r = a_col[j] & ~(Mask{1} << j); r != 0; r &= r - 1) {
      const std::size_t i = lowest(r);
      s.gather_a[ng] = static_cast<Offset>(j * N + i);
      s.gather_j[ng++] = static_cast<Offset>(std::size_t{s.order[i]} * N + s.order[j]);
    }
    for (Mask r = col[j] & ~a_col[j]; r != 0; r &= r - 1)
      s.fill[nf++] = static_cast<Offset>(j * N + lowest(r));
  }
  s.gather_count = ng;
  s.fill_count = nf;
  std::size_t ne = 0;
  for (std::size_t i = 0; i < N; ++i) {
    s.l_row_begin[i] = static_cast<Offset>(ne);
    for (Mask c = row[i] & ((Mask{1} << i) - 1); c != 0; c &= c - 1) {
      const std::size_t k = lowest(c);
      s.l_row_col[ne] = static_cast<StateIndex>(k);
      s.l_row_offset[ne++] = static_cast<Offset>(k * N + i);
    }
  }
  s.l_row_begin[N] = static_cast<Offset>(ne);
  return s;
}

}  // namespace afsim
