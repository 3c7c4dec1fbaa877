// The analytic Jacobian of the circulation against central finite differences of the RHS.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/rhythm/beat_schedule.hpp"

namespace afsim {
namespace {

struct Case {
  const char* name;
  std::vector<std::string> overrides;
};

/// Max over entries of |J_a - J_fd| / (|J_fd| + scale_i), with a row scale so that tiny
/// entries next to large ones in the same row do not dominate.
double compare(const Circulation& c, double t, State y, const BeatDrive& drive,
               const std::array<LeafletState, kValveCount>& lf, std::size_t* worst_i = nullptr,
               std::size_t* worst_j = nullptr) {
  constexpr std::size_t n = kStateCount;
  std::vector<double> J(n * n);
  c.jacobian(t, y.data(), J.data(), drive, lf);
  double worst = 0;
  std::vector<double> rowmax(n, 0.0);
  std::vector<double> fd(n * n);
  for (std::size_t j = 0; j < n; ++j) {
    // A held leaflet's angle is a constant of the mode: its column is zero by definition
    // (Circulation::jacobian), whatever the flows' dependence on it.
    bool held_column = false;
    for (std::size_t k = 0; k < kValveCount; ++k)
      held_column = held_column || ((j == state::theta_mi + k || j == state::omega_mi + k) &&
                                    lf[k] != LeafletState::free);
    if (held_column) {
      for (std::size_t i = 0; i < n; ++i) fd[i * n + j] = 0.0;
      continue;
    }
    const double h = 1e-6 * std::fmax(1.0, std::fabs(y[j]));
    State yp = y, ym = y, fp{}, fm{};
    yp[j] += h;
    ym[j] -= h;
    c.derivatives(t, yp.data(), fp.data(), drive, lf);
    c.derivatives(t, ym.data(), fm.data(), drive, lf);
    for (std::size_t i = 0; i < n; ++i) {
      fd[i * n + j] = (fp[i] - fm[i]) / (2 * h);
      rowmax[i] = std::fmax(rowmax[i], std::fabs(fd[i * n + j]));
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double e = std::fabs(J[i * n + j] - fd[i * n + j]) /
                       (1e-6 * rowmax[i] + 1e-9 + std::fabs(fd[i * n + j]));
      if (e > worst) {
        worst = e;
        if (worst_i) *worst_i = i;
        if (worst_j) *worst_j = j;
      }
    }
  return worst;
}

TEST(AnalyticJacobian, MatchesFiniteDifferencesAlongARun) {
  // States sampled along a real AF and NSR run, with the leaflet states of that moment,
  // cover open, closing and closed valves and the whole activation cycle.
  const std::vector<Case> cases = {
      {"af", {}}, {"nsr", {"rhythm.kind = \"nsr\"", "activation.atria_active = true"}}};
  for (const auto& cs : cases) {
    ConfigRequest req;
    req.preset = "anselmino2015-af";
    req.overrides.assign(cs.overrides.begin(), cs.overrides.end());
    const Parameters p = load_parameters(req);
    const Circulation c(p);
    BeatSchedule sched(p, make_rr_generator(p.rhythm, 3, 0));
    Beat b = sched.next();
    State y = c.initial_state();
    using L = LeafletState;
    const std::array<std::array<L, kValveCount>, 3> configs = {{
        {L::free, L::free, L::free, L::free},
        {L::at_min, L::free, L::at_min, L::free},     // systole: AV valves held shut
        {L::at_max, L::at_min, L::at_max, L::at_min}  // diastole
    }};
    for (const auto& lf : configs)
      // Perturbed states away from the non-smooth points (|dP| = delta and the stops).
      for (int k = 0; k < 40; ++k) {
        const double t = b.onset_s + b.rr_s * (k + 0.5) / 40.0;
        State yk = y;
        yk[state::V_lv] = 60 + 2.0 * k;
        yk[state::P_sas] = 80 + 0.5 * k;
        yk[state::theta_ao] = 0.2 + 0.025 * k;
        yk[state::theta_mi] = 1.2 - 0.025 * k;
        yk[state::theta_ti] = 0.5;
        yk[state::theta_po] = 0.9;
        yk[state::omega_ao] = 3.0 - 0.1 * k;
        std::size_t wi = 0, wj = 0;
        const double e = compare(c, t, yk, b.drive, lf, &wi, &wj);
        EXPECT_LT(e, 1e-4) << cs.name << " sample " << k << " worst (" << state_names()[wi] << ", "
                           << state_names()[wj] << ")";
      }
  }
}

}  // namespace
}  // namespace afsim

namespace afsim {
namespace {

/// A preset's circulation, its first beat, and a state in the middle of the cycle (LV 120 ml,
/// aortic and mitral leaflets part open) for the checks at fixed y.
struct FirstBeat {
  explicit FirstBeat(const char* preset)
      : params(load_parameters([preset] {
          ConfigRequest r;
          r.preset = preset;
          return r;
        }())),
        circulation(params),
        beat(BeatSchedule(params, make_rr_generator(params.rhythm, 3, 0)).next()),
        y(circulation.initial_state()) {
    y[state::V_lv] = 120;
    y[state::theta_ao] = 0.6;
    y[state::theta_mi] = 0.4;
  }
  Parameters params;
  Circulation circulation;
  Beat beat;
  State y;
};

TEST(AnalyticTimeDerivative, MatchesFiniteDifferencesInTimeOverTheCycle) {
  // df/dt at fixed y against a central difference in t, through contraction, relaxation and
  // (NSR) the atrial bump, where de/dt is largest; at rest (e constant) it is exactly 0.
  for (const char* preset : {"anselmino2015-af", "nsr"}) {
    const FirstBeat fb(preset);
    const Circulation& c = fb.circulation;
    const Beat& b = fb.beat;
    const State& y = fb.y;
    using L = LeafletState;
    const std::array<L, kValveCount> lf = {L::free, L::free, L::free, L::free};
    for (int k = 0; k < 200; ++k) {
      const double t = b.onset_s + b.rr_s * (k + 0.5) / 200.0;
      State a{}, fp{}, fm{};
      c.time_derivative(t, y.data(), a.data(), b.drive, lf);
      const double h = 1e-7;
      c.derivatives(t + h, y.data(), fp.data(), b.drive, lf);
      c.derivatives(t - h, y.data(), fm.data(), b.drive, lf);
      double scale = 0;
      for (std::size_t i = 0; i < kStateCount; ++i) scale = std::fmax(scale, std::fabs(a[i]));
      for (std::size_t i = 0; i < kStateCount; ++i) {
        const double fd = (fp[i] - fm[i]) / (2 * h);
        // Measured: central-difference error ~1e-7 of the row scale away from the kinks.
        EXPECT_NEAR(a[i], fd, 1e-5 * scale + 1e-9)
            << preset << " t = " << t << " state " << state_names()[i];
      }
    }
  }
}

TEST(Linearisation, IsTheThreeSeparateEvaluationsBitForBit) {
  // Circulation::linearisation (a Rosenbrock step's start) shares the activations and the
  // algebraic quantities of f, J and df/dt: the same numbers as the three calls, exactly, over
  // the cycle, with leaflets free and held, for AF (passive atria) and NSR (atrial bumps).
  for (const char* preset : {"anselmino2015-af", "nsr"}) {
    const FirstBeat fb(preset);
    const Circulation& c = fb.circulation;
    const Beat& b = fb.beat;
    const State& y = fb.y;
    using L = LeafletState;
    for (const std::array<L, kValveCount>& lf :
         {std::array<L, kValveCount>{L::free, L::free, L::free, L::free},
          std::array<L, kValveCount>{L::at_min, L::free, L::at_max, L::at_min}}) {
      for (int k = 0; k < 100; ++k) {
        const double t = b.onset_s + b.rr_s * (k + 0.5) / 100.0;
        State f{}, dfdt{}, f1{}, dfdt1{};
        std::vector<double> J(kStateCount * kStateCount), J1(J.size());
        c.derivatives(t, y.data(), f.data(), b.drive, lf);
        c.jacobian(t, y.data(), J.data(), b.drive, lf);
        c.time_derivative(t, y.data(), dfdt.data(), b.drive, lf);
        c.linearisation(t, y.data(), f1.data(), J1.data(), dfdt1.data(), b.drive, lf);
        EXPECT_EQ(f, f1) << preset << " t = " << t;
        EXPECT_EQ(J, J1) << preset << " t = " << t;
        EXPECT_EQ(dfdt, dfdt1) << preset << " t = " << t;
      }
    }
  }
}

}  // namespace
}  // namespace afsim
