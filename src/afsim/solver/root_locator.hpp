#pragma once
// Event (root) location on the dense output of one accepted step, for every one-step method.
//
// Scalar: the Illinois variant of regula falsi (Dowell & Jarratt 1971, BIT 11:168; the method of
// CVODE's cvRootfind and of Hairer's codes' event location). On a bracket [lo, hi] with g(lo),
// g(hi) of opposite signs the next point is the secant root
//   c = hi - g(hi) (hi - lo) / (g(hi) - g(lo)),
// kept at least tol/2 inside the bracket (so that once c is within tol/2 of the root, the next
// bracket is below tol); c replaces the end whose sign it shares. When the same end is kept twice
// in a row its g is halved (the Illinois modification), which turns regula falsi's one-sided
// linear convergence into superlinear convergence (order ~1.44) with both ends moving.
// The search stops when hi - lo <= tol and returns hi, the end AFTER the sign change: the state
// at the returned time is already past the crossing (g has the sign of g(b) there, or is 0), so
// the caller that restarts there with the new mode sees the event as having happened.
//
// Cost (tests/solver/test_root_locator.cpp, to 1e-10): 4 evaluations for sin on a 0.1 s bracket,
// 13 for exp(t) - 10 on [0, 5], 14 for a steep tanh; where g is flat at the root convergence is
// only linear: 61 for a triple root, 23 for the first of two roots 1e-6 apart. (A bisection step
// after 3 iterations that fail to halve the bracket was tried and made those worse, 86 and 73:
// Illinois' far end stays put for a few iterations by design.)
//
// Exact zeros: g(a) == 0 returns a, g(b) == 0 returns b, an iterate with g(c) == 0 returns c (the
// crossing itself, which counts as reached). g(a), g(b) of the same sign (no bracket) returns NaN.
//
// Tolerance: tol is absolute in t, but a bracket cannot be narrower than the spacing of doubles
// near t: the tolerance used is max(t_tol_s, 4 eps max(|a|, |b|)) (eps = 2.2e-16; at t = 1e5 s
// that is 8.9e-11 s, at t = 1e6 s 8.9e-10 s, above the project's 1e-10 s).
//
// Several functions (RootSearch<M>, like CVODE's CVodeGetRootInfo): the earliest t in (t0, t1] at
// which any component changes sign. The component whose linear (secant) estimate is earliest is
// located first; its final bracket [lo, hi] is then the window in which the earliest root lies
// unless some other component already changed sign at lo, in which case that one is located on
// [t0, lo] and the window shrinks again, until no component has changed sign at the lower end of
// the bracket. The root is the upper end hi; every component that changed sign at hi is reported
// (+1 crossed increasing, -1 decreasing), i.e. all that crossed in (lo, hi], hi - lo <= tol.
//
// A component with g(t0) == 0 exactly has no root at t0 (it is where the last event was located).
// Its sign "just after t0" is taken at t0 + min(tol, (t1 - t0) / 2) (one evaluation of all
// components, only when some g(t0) is 0); it has a root in the step when its sign at t1 differs
// from that sign. If it is still exactly 0 there, it is ignored for this step (CVODE masks such
// a component in the same way until it leaves zero).
// A component with g == 0 exactly at t1 (or at an iterate) has reached its root there.
//
// Known limit, as of every locator working on the signs at the ends: a component that changes
// sign and comes back within one step (an even number of crossings) is not seen, and of several
// crossings of one component in a step the one found is not necessarily its earliest unless
// another component's window isolates it. The step size (the solver's error control, or h_max)
// must resolve the events.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace afsim {

namespace detail {

inline double root_tolerance(double a, double b, double t_tol_s) {
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return std::max(t_tol_s, 4.0 * std::numeric_limits<double>::epsilon() * scale);
}

/// Final bracket of an Illinois search; lo == hi when an exact zero was hit.
struct IllinoisBracket {
  double lo = 0;
  double hi = 0;
  int iterations = 0;  ///< evaluations of g made by the search
  bool converged = false;
};

/// Illinois iteration on [a, b] (ga, gb nonzero, opposite signs). `moved(bool hi_replaced)` is
/// called after each evaluation that moved an end (not after one that hit an exact zero).
template <class G, class Moved>
IllinoisBracket illinois_bracket(G&& g, double a, double ga, double b, double gb, double tol,
                                 int max_iter, Moved&& moved) {
  IllinoisBracket r{a, b, 0, false};
  double glo = ga;
  double ghi = gb;
  int kept = 0;  // +1: hi was replaced last time (lo kept), -1: lo was replaced
  while (r.hi - r.lo > tol) {
    if (r.iterations >= max_iter) return r;
    const double margin = 0.5 * tol;
    double c = r.hi - ghi * (r.hi - r.lo) / (ghi - glo);
    if (!(c >= r.lo + margin)) c = r.lo + margin;  // also catches a NaN secant
    if (c > r.hi - margin) c = r.hi - margin;
    const double gc = g(c);
    ++r.iterations;
    if (gc == 0) {
      r.lo = c;
      r.hi = c;
      r.converged = true;
      return r;
    }
    if ((gc > 0) == (ghi > 0)) {
      r.hi = c;
      ghi = gc;
      if (kept == +1) glo *= 0.5;
      kept = +1;
      moved(true);
    } else {
      r.lo = c;
      glo = gc;
      if (kept == -1) ghi *= 0.5;
      kept = -1;
      moved(false);
    }
  }
  r.converged = true;
  return r;
}

}  // namespace detail

/// A root of g in [a, b] (a < b, g(a) = ga and g(b) = gb of opposite signs) to within t_tol_s:
/// the end after the sign change of a final bracket no wider than the tolerance (see the header
/// comment for exact zeros and the tolerance floor). If `iterations` is given it receives the
/// number of evaluations of g. After max_iter evaluations the search stops and returns the upper
/// end of the bracket it has.
template <class F>
double illinois_root(F&& g, double a, double ga, double b, double gb, double t_tol_s, int max_iter,
                     int* iterations = nullptr) {
  if (iterations != nullptr) *iterations = 0;
  if (ga == 0) return a;
  if (gb == 0) return b;
  if ((ga > 0) == (gb > 0)) return std::numeric_limits<double>::quiet_NaN();
  const auto r =
      detail::illinois_bracket(std::forward<F>(g), a, ga, b, gb,
                               detail::root_tolerance(a, b, t_tol_s), max_iter, [](bool) {});
  if (iterations != nullptr) *iterations = r.iterations;
  return r.hi;
}

/// Earliest sign change of M functions on (t0, t1].
template <std::size_t M>
struct RootSearch {
  struct Result {
    bool found = false;
    double t_root_s = 0;    ///< upper end of the final bracket (past the crossing); t1 if !found
    double t_before_s = 0;  ///< lower end: no component has changed sign there
    std::array<int, M> direction{};  ///< +1 crossed increasing, -1 decreasing, 0 no root
    std::array<double, M> g_root{};  ///< g at t_root_s
    int evaluations = 0;             ///< calls of eval
    bool converged = true;           ///< every Illinois search reached the tolerance
  };

  double t_tol_s = 1e-10;
  int max_iter = 100;  ///< per Illinois search

  /// g0 = g(t0), g1 = g(t1); eval(t, g_out) writes g(t) for t in (t0, t1).
  template <class Eval>
  Result find(double t0, const std::array<double, M>& g0, double t1,
              const std::array<double, M>& g1, Eval&& eval) const {
    Result res;
    res.t_root_s = t1;
    res.t_before_s = t1;
    const double tol = detail::root_tolerance(t0, t1, t_tol_s);

    // Sign just after t0 (and the lower end of each component's search).
    std::array<int, M> s0{};
    std::array<double, M> g_start = g0;
    std::array<double, M> t_start{};
    t_start.fill(t0);
    bool any_zero = false;
    for (std::size_t k = 0; k < M; ++k) {
      s0[k] = g0[k] > 0 ? 1 : (g0[k] < 0 ? -1 : 0);
      any_zero = any_zero || g0[k] == 0;
    }
    double t_eps = t0;
    std::array<double, M> g_eps = g0;
    if (any_zero) {
      t_eps = t0 + std::min(tol, 0.5 * (t1 - t0));
      eval(t_eps, g_eps);
      ++res.evaluations;
      for (std::size_t k = 0; k < M; ++k) {
        if (g0[k] != 0) continue;
        s0[k] = g_eps[k] > 0 ? 1 : (g_eps[k] < 0 ? -1 : 0);
        g_start[k] = g_eps[k];
        t_start[k] = t_eps;
      }
    }
    // Changed sign at a point with values g: reached zero or the opposite sign.
    auto changed = [&](std::size_t k, const std::array<double, M>& g) {
      return s0[k] != 0 && (g[k] == 0 || (g[k] > 0) != (s0[k] > 0));
    };
    // Strictly past the root at a point (a zero there is a root at that point, not before it).
    auto crossed_strictly = [&](std::size_t k, const std::array<double, M>& g) {
      return s0[k] != 0 && g[k] != 0 && (g[k] > 0) != (s0[k] > 0);
    };

    double lo = t1;  // lower end of the current bracket (t1 before the first search)
    std::array<double, M> g_lo = g1;
    double hi = t1;
    std::array<double, M> g_hi = g1;
    bool any = false;
    for (std::size_t k = 0; k < M; ++k) any = any || changed(k, g1);
    if (!any) return res;

    // The first search runs on [t0, t1], where a zero at t1 is a root at t1 and needs no search.
    bool first = true;
    for (;;) {
      // Among the components that changed sign before the window, the earliest secant estimate.
      std::size_t best = M;
      double best_estimate = 0;
      for (std::size_t k = 0; k < M; ++k) {
        if (!(first ? changed(k, g_lo) : crossed_strictly(k, g_lo))) continue;
        if (g_lo[k] == 0) continue;        // (first pass only) its root is at t1 itself
        if (!(t_start[k] < lo)) continue;  // left zero after the window (within tol of t0)
        const double ta = t_start[k];
        const double est = ta - g_start[k] * (lo - ta) / (g_lo[k] - g_start[k]);
        if (best == M || est < best_estimate) {
          best = k;
          best_estimate = est;
        }
      }
      first = false;
      if (best == M) break;

      std::array<double, M> g_c{};
      std::array<double, M> g_new_lo{};
      std::array<double, M> g_new_hi = g_lo;
      const auto r = detail::illinois_bracket(
          [&](double t) {
            eval(t, g_c);
            ++res.evaluations;
            return g_c[best];
          },
          t_start[best], g_start[best], lo, g_lo[best], tol, max_iter,
          [&](bool hi_replaced) {
            if (hi_replaced) {
              g_new_hi = g_c;
            } else {
              g_new_lo = g_c;
            }
          });
      res.converged = res.converged && r.converged;
      if (r.lo == r.hi) {  // exact zero at an iterate
        g_new_lo = g_c;
        g_new_hi = g_c;
      } else if (r.lo == t_start[best]) {
        // The lower end never moved: it is t0 or t0 + eps, whose values are known.
        g_new_lo = r.lo == t0 ? g0 : g_eps;
      }
      lo = r.lo;
      hi = r.hi;
      g_lo = g_new_lo;
      g_hi = g_new_hi;
    }

    res.found = true;
    res.t_root_s = hi;
    res.t_before_s = lo;
    res.g_root = g_hi;
    for (std::size_t k = 0; k < M; ++k) {
      if (changed(k, g_hi)) res.direction[k] = s0[k] > 0 ? -1 : +1;
    }
    return res;
  }
};

}  // namespace afsim
