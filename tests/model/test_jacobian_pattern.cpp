// model/jacobian_pattern.hpp: the circulation's Jacobian pattern, known when compiling, against
// the Jacobians of every preset and valve law in every leaflet mode over the cycle. Inside: no
// Jacobian has a non-zero outside it (StaticSparseNewtonMatrix relies on it); tight: every
// entry of it is non-zero in some Jacobian (an entry too many costs fill-in and operations).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "afsim/input/config_loader.hpp"
#include "afsim/model/circulation.hpp"
#include "afsim/model/jacobian_pattern.hpp"
#include "afsim/rhythm/beat_schedule.hpp"

namespace afsim {
namespace {

TEST(JacobianPattern, HoldsEveryJacobianOfEveryPresetAndValveLawAndNoEntryMore) {
  constexpr std::array<std::uint64_t, kStateCount> pattern = circulation_jacobian_pattern();
  std::array<std::uint64_t, kStateCount> seen{};
  using L = LeafletState;
  constexpr std::array<L, 3> modes = {L::free, L::at_min, L::at_max};
  for (const char* preset : {"anselmino2015-af", "nsr", "korakianitis-shi-2006"})
    for (const char* law : {"dynamic", "ideal"}) {
      ConfigRequest req;
      req.preset = preset;
      req.overrides = {std::string("valves.model = \"") + law + "\"",
                       "simulation.closure = \"auto\""};
      const Parameters p = load_parameters(req);
      const Circulation c(p);
      BeatSchedule sched(p, make_rr_generator(p.rhythm, 3, 0));
      const Beat b = sched.next();
      const State y0 = c.initial_state();
      std::vector<double> J(kStateCount * kStateCount);
      for (std::size_t m = 0; m < 81; ++m) {  // the 3^4 leaflet modes
        std::array<L, kValveCount> lf{};
        for (std::size_t k = 0, r = m; k < kValveCount; ++k, r /= 3) lf[k] = modes[r % 3];
        for (int s = 0; s < 12; ++s) {
          const double t = b.onset_s + b.rr_s * (s + 0.5) / 12.0;
          State y = y0;  // valves part open, flows under way: no entry is zero by accident
          y[state::V_lv] = 60 + 8.0 * s;
          y[state::P_sas] = 70 + 3.0 * s;
          for (std::size_t k = 0; k < kValveCount; ++k) {
            y[state::theta_mi + k] = 0.3 + 0.05 * s + 0.1 * static_cast<double>(k);
            y[state::omega_mi + k] = 1.0 - 0.2 * s;
          }
          c.jacobian(t, y.data(), J.data(), b.drive, lf);
          for (std::size_t i = 0; i < kStateCount; ++i)
            for (std::size_t j = 0; j < kStateCount; ++j) {
              if (J[i * kStateCount + j] == 0.0) continue;
              seen[i] |= std::uint64_t{1} << j;
              EXPECT_TRUE((pattern[i] >> j) & 1u)
                  << preset << ", " << law << ": d(" << state_names()[i] << ")/d("
                  << state_names()[j] << ") = " << J[i * kStateCount + j] << " outside the pattern";
            }
        }
      }
    }
  for (std::size_t i = 0; i < kStateCount; ++i)
    for (std::size_t j = 0; j < kStateCount; ++j)
      if ((pattern[i] >> j) & 1u) {
        EXPECT_TRUE((seen[i] >> j) & 1u) << "d(" << state_names()[i] << ")/d(" << state_names()[j]
                                         << ") is in the pattern but zero in every Jacobian";
      }
}

}  // namespace
}  // namespace afsim
