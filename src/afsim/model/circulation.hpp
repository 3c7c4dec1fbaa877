#pragma once
// The closed loop (docs/model.md section 1):
//   la -(mitral)-> lv -(aortic)-> sas -> sat -> [sar, scp] -> svn -> ra -(tricuspid)-> rv
//   -(pulmonary)-> pas -> pat -> [par, pcp] -> pvn -> la
// 22 ODE states: 4 chamber volumes, sinus and artery (P, Q) of both circuits, venous
// pressures, and (theta, omega) of the four valves. Units: ml, mmHg, ml/s, rad, rad/s.
//   dV_la = Q_pvn - Q_mi     dV_lv = Q_mi - Q_ao     dV_ra = Q_svn - Q_ti   dV_rv = Q_ti - Q_po
//   Q_svn = (P_svn - P_ra) / R_svn                   Q_pvn = (P_pvn - P_la) / R_pvn
// Total blood volume sum(V_chambers) + sum(C P) is an exact invariant of these equations.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "afsim/model/activation.hpp"
#include "afsim/model/beat_drive.hpp"
#include "afsim/model/chamber.hpp"
#include "afsim/model/parameters.hpp"
#include "afsim/model/valve.hpp"
#include "afsim/model/vessel.hpp"

namespace afsim {

namespace state {
enum : std::size_t {
  V_la,
  V_lv,
  V_ra,
  V_rv,
  P_sas,
  Q_sas,
  P_sat,
  Q_sat,
  P_svn,
  P_pas,
  Q_pas,
  P_pat,
  Q_pat,
  P_pvn,
  theta_mi,
  theta_ao,
  theta_ti,
  theta_po,
  omega_mi,
  omega_ao,
  omega_ti,
  omega_po,
  count
};
}  // namespace state
inline constexpr std::size_t kStateCount = state::count;
using State = std::array<double, kStateCount>;

enum class ValveId : std::size_t { mitral, aortic, tricuspid, pulmonary };
inline constexpr std::size_t kValveCount = 4;

/// What physical quantity a state is (for per-kind absolute tolerances).
enum class StateKind : std::uint8_t { volume, pressure, flow, angle, angular_velocity };
constexpr StateKind state_kind(std::size_t i) {
  using enum StateKind;
  if (i <= state::V_rv) return volume;
  if (i == state::Q_sas || i == state::Q_sat || i == state::Q_pas || i == state::Q_pat) return flow;
  if (i < state::theta_mi) return pressure;
  if (i < state::omega_mi) return angle;
  return angular_velocity;
}

/// The typical magnitude of state i (solver.state_scale of its kind).
constexpr double typical_magnitude(const StateScales& s, std::size_t i) {
  switch (state_kind(i)) {
    case StateKind::volume:
      return s.volume_ml;
    case StateKind::pressure:
      return s.pressure_mmHg;
    case StateKind::flow:
      return s.flow_ml_per_s;
    case StateKind::angle:
      return s.angle_rad;
    case StateKind::angular_velocity:
      return s.angular_velocity_rad_per_s;
  }
  return 1.0;
}

/// Names of the states for trace output (e.g. "V_lv_ml", "theta_ao_rad").
const std::array<std::string_view, kStateCount>& state_names();

/// The algebraic quantities of the circuit at one instant (functions of t and the state):
/// chamber pressures, valve and venous flows, dP_lv/dt, valve gradients, leaflet accelerations.
struct AlgebraicQuantities {
  double P_la = 0, P_lv = 0, P_ra = 0, P_rv = 0;
  double Q_mi = 0, Q_ao = 0, Q_ti = 0, Q_po = 0, Q_svn = 0, Q_pvn = 0;
  double dP_lv_dt = 0;
  std::array<double, kValveCount> dP{};     ///< upstream - downstream pressure per valve
  std::array<double, kValveCount> accel{};  ///< free-leaflet angular acceleration
};

class Circulation {
 public:
  explicit Circulation(const Parameters& p);

  /// dy/dt at (t, y) for the given beat drive and leaflet states; fills `d` if non-null.
  void derivatives(double t_s, const double* y, double* dydt, const BeatDrive& drive,
                   const std::array<LeafletState, kValveCount>& leaflets,
                   AlgebraicQuantities* d = nullptr) const;
  /// Analytic Jacobian J[i * kStateCount + j] = d(dy_i/dt)/dy_j (row-major), same inputs. The
  /// rows and columns of a held leaflet's theta and omega are zero (constants of the mode).
  void jacobian(double t_s, const double* y, double* J, const BeatDrive& drive,
                const std::array<LeafletState, kValveCount>& leaflets) const;
  /// df/dt at fixed y (for Rosenbrock methods). t enters only through the chamber pressures,
  /// dP_ch/dt = E_A,ch de/dt (V_ch - V0,ch), and f depends on V_ch only through P_ch, so
  /// df/dt = sum_ch (df/dV_ch) (dP_ch/dt) / E_ch(t).
  void time_derivative(double t_s, const double* y, double* dfdt, const BeatDrive& drive,
                       const std::array<LeafletState, kValveCount>& leaflets) const;
  /// dy/dt, the Jacobian and df/dt at one (t, y) (a Rosenbrock step's start): the same numbers
  /// as derivatives(), jacobian() and time_derivative(), from one evaluation of the activations
  /// and the algebraic quantities and one Jacobian.
  void linearisation(double t_s, const double* y, double* dydt, double* J, double* dfdt,
                     const BeatDrive& drive,
                     const std::array<LeafletState, kValveCount>& leaflets) const;
  /// Algebraic quantities only (pressures, flows, valve forces).
  AlgebraicQuantities derived(double t_s, const double* y, const BeatDrive& drive) const;

  State initial_state() const;
  double total_volume_ml(const double* y) const;

  const ValveLaw& valve(ValveId v) const { return valves_[static_cast<std::size_t>(v)]; }
  /// The leaflet of valve v, or null when its law has none (ideal orifice).
  const DynamicValve* leaflet(ValveId v) const { return leaflet_of(valve(v)); }
  /// Whether the valves have leaflets (all four share one law, `valves.model`).
  bool has_leaflets() const { return leaflet_of(valves_[0]) != nullptr; }
  const Chamber& lv() const { return lv_; }
  double C_sas() const { return sas_.C_ml_per_mmHg; }
  double C_pas() const { return pas_.C_ml_per_mmHg; }

 private:
  struct Activations {
    Activation ventricle, atria;
    Chamber lv;  ///< the LV with this beat's E_active
  };
  Activations activations(double t_s, const BeatDrive& drive) const;
  /// Chamber elastances E(t) [mmHg/ml] for the activations (la, lv, ra, rv).
  std::array<double, 4> elastances(const Activations& a) const;
  /// Whether any chamber's elastance changes with t (df/dt is zero otherwise).
  bool elastance_changes(const Activations& a) const;
  AlgebraicQuantities derived_at(const Activations& a, const double* y) const;
  void derivatives_from(const AlgebraicQuantities& d, const double* y, double* dydt,
                        const std::array<LeafletState, kValveCount>& leaflets) const;
  void jacobian_from(const Activations& a, const AlgebraicQuantities& d, const double* y, double* J,
                     const std::array<LeafletState, kValveCount>& leaflets) const;
  /// df/dt = sum_ch (df/dV_ch) (dP_ch/dt) / E_ch(t) from the Jacobian J at the same (t, y).
  void time_derivative_from(const Activations& a, const double* J, const double* y,
                            double* dfdt) const;
  Chamber la_, lv_, ra_, rv_;
  bool atria_active_;
  std::array<ValveLaw, kValveCount> valves_;
  RlcSegment sas_, sat_, pas_, pat_;
  RcSegment svn_, pvn_;
  InitialConditions initial_;
};

}  // namespace afsim
