#pragma once
// The structural sparsity of the circulation's Jacobian: row i has bit j set where
// d(dy_i/dt)/dy_j can be non-zero in some mode (every leaflet free; a held leaflet or an ideal
// valve only zeroes entries). It mirrors Circulation::jacobian_from entry by entry, so that a
// Newton matrix can be analysed when compiling (solver/static_sparse_newton_matrix.hpp);
// tests/model/test_jacobian_pattern.cpp checks that every Jacobian of every preset and valve
// law stays inside it.
#include <array>
#include <cstddef>
#include <cstdint>

#include "afsim/model/circulation.hpp"

namespace afsim {

constexpr std::array<std::uint64_t, kStateCount> circulation_jacobian_pattern() {
  namespace s = state;
  std::array<std::uint64_t, kStateCount> rows{};
  auto set = [&rows](std::size_t i, std::size_t j) { rows[i] |= std::uint64_t{1} << j; };
  // Valve k: its flow depends on an upstream and a downstream port state (and its angle) and
  // enters two rows; its leaflet's acceleration depends on the same pressures and its own
  // angle and velocity.
  constexpr std::array<std::array<std::size_t, 2>, kValveCount> ports = {{
      {s::V_la, s::V_lv},
      {s::V_lv, s::P_sas},
      {s::V_ra, s::V_rv},
      {s::V_rv, s::P_pas},
  }};
  for (std::size_t k = 0; k < kValveCount; ++k) {
    const std::size_t theta = s::theta_mi + k, omega = s::omega_mi + k;
    for (std::size_t row : ports[k]) {  // the rows the flow enters are its two ports
      set(row, ports[k][0]);
      set(row, ports[k][1]);
      set(row, theta);
    }
    set(theta, omega);
    set(omega, ports[k][0]);
    set(omega, ports[k][1]);
    set(omega, theta);
    set(omega, omega);
  }
  // Venous return into the atria.
  set(s::V_ra, s::P_svn);
  set(s::V_ra, s::V_ra);
  set(s::P_svn, s::P_svn);
  set(s::P_svn, s::V_ra);
  set(s::V_la, s::P_pvn);
  set(s::V_la, s::V_la);
  set(s::P_pvn, s::P_pvn);
  set(s::P_pvn, s::V_la);
  // R-L-C segments: C dP/dt = Q_in - Q, L dQ/dt = P - P_down - R Q; the next node's inflow.
  constexpr std::array<std::array<std::size_t, 4>, 4> segments = {{
      {s::P_sas, s::Q_sas, s::P_sat, s::P_sat},
      {s::P_sat, s::Q_sat, s::P_svn, s::P_svn},
      {s::P_pas, s::Q_pas, s::P_pat, s::P_pat},
      {s::P_pat, s::Q_pat, s::P_pvn, s::P_pvn},
  }};
  for (const auto& [P, Q, P_down, next] : segments) {
    set(P, Q);
    set(Q, P);
    set(Q, P_down);
    set(Q, Q);
    set(next, Q);
  }
  return rows;
}

/// The pattern as a type, for StaticSparseNewtonMatrix.
struct CirculationJacobianPattern {
  static constexpr std::array<std::uint64_t, kStateCount> rows = circulation_jacobian_pattern();
};

}  // namespace afsim
