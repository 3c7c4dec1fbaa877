#pragma once
// The single list of configuration keys: name, unit, admissible range, and the field of
// Parameters each fills. Loading, validation, printing and JSON output all walk this list.
//
// A visitor provides:
//   number(key, double& field, unit, Range)
//   integer(key, int64_t& field, unit, Range)    (also used for the uint64 seed)
//   flag(key, bool& field)
//   choice(key, Enum& field, table of {"name", Enum::value})
//   text(key, std::string& field, TextKind)      (a string; TextKind::path: a file name that
//                                                 the loader resolves, see config_loader.hpp)
#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <utility>

#include "afsim/model/parameters.hpp"

namespace afsim {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range closed(double lo, double hi) { return {lo, hi}; }
  bool contains(double v) const {
    if (min_exclusive ? !(v > min) : !(v >= min)) return false;
    if (max_exclusive ? !(v < max) : !(v <= max)) return false;
    return true;
  }
};

/// What a text key holds: free text, or the name of a file (resolved when loaded: a relative
/// path against the directory of the config file that gave it, else the working directory).
enum class TextKind { plain, path };

/// A visitor's no-op defaults: a visitor that looks at some kinds of key only derives from it
/// and defines those members (its own hide these).
struct SchemaVisitor {
  template <class F>
  void number(std::string_view, std::string_view, F&, std::string_view, const Range&) {}
  template <class F>
  void integer(std::string_view, std::string_view, F&, std::string_view, const Range&) {}
  template <class F>
  void seed(std::string_view, std::string_view, F&) {}
  template <class F>
  void flag(std::string_view, std::string_view, F&) {}
  template <class E, class T>
  void choice(std::string_view, std::string_view, E&, const T&) {}
  template <class F>
  void text(std::string_view, std::string_view, F&, TextKind) {}
};

template <class P, class V>
void visit_parameters(P& p, V&& v) {
  const Range pos = Range::positive();
  const Range nonneg = Range::non_negative();
  auto chamber = [&](const char* prefix, auto& c) {
    const std::string_view pre(prefix);
    v.number(pre, "E_active_mmHg_per_ml", c.E_active_mmHg_per_ml, "mmHg/ml", nonneg);
    v.number(pre, "E_passive_mmHg_per_ml", c.E_passive_mmHg_per_ml, "mmHg/ml", pos);
    v.number(pre, "V0_ml", c.V0_ml, "ml", nonneg);
  };
  v.number("heart", "pressure_offset_mmHg", p.heart.pressure_offset_mmHg, "mmHg",
           Range::closed(-50, 50));
  chamber("heart.la", p.heart.la);
  chamber("heart.lv", p.heart.lv);
  chamber("heart.ra", p.heart.ra);
  chamber("heart.rv", p.heart.rv);

  v.number("activation", "T_vcp_at_1s_s", p.activation.T_vcp_at_1s_s, "s", Range{0, 1, true});
  v.number("activation", "T_vrp_at_1s_s", p.activation.T_vrp_at_1s_s, "s", Range{0, 1, true});
  v.choice("activation", "systole_scaling", p.activation.systole_scaling, kSystoleScalings);
  v.flag("activation", "atria_active", p.activation.atria_active);
  v.number("activation", "atrial_onset_fraction", p.activation.atrial_onset_fraction, "1",
           Range::closed(0, 1));
  v.number("activation", "atrial_duration_fraction", p.activation.atrial_duration_fraction, "1",
           Range{0, 1, true});

  v.choice("valves", "model", p.valves.model, kValveModels);
  v.number("valves", "sqrt_regularisation_dP_mmHg", p.valves.sqrt_regularisation_dP_mmHg, "mmHg",
           Range{0, 1, true, false});
  auto valve = [&](const char* prefix, auto& w) {
    const std::string_view pre(prefix);
    v.number(pre, "CQ_ml_per_s_per_sqrt_mmHg", w.CQ_ml_per_s_per_sqrt_mmHg, "ml/(s mmHg^0.5)", pos);
    v.number(pre, "Kp_rad_per_s2_per_mmHg", w.Kp_rad_per_s2_per_mmHg, "rad/(s^2 mmHg)", nonneg);
    v.number(pre, "Kf_per_s", w.Kf_per_s, "1/s", nonneg);
    v.number(pre, "Kb_rad_per_s_per_ml", w.Kb_rad_per_s_per_ml, "rad/(s ml)", nonneg);
    v.number(pre, "Kv_rad_per_s_per_ml", w.Kv_rad_per_s_per_ml, "rad/(s ml)", nonneg);
    v.number(pre, "theta_min_deg", w.theta_min_deg, "deg", Range{0, 90, true, true});
    v.number(pre, "theta_max_deg", w.theta_max_deg, "deg", Range{0, 90, true, false});
  };
  valve("valves.mitral", p.valves.mitral);
  valve("valves.aortic", p.valves.aortic);
  valve("valves.tricuspid", p.valves.tricuspid);
  valve("valves.pulmonary", p.valves.pulmonary);

  auto circuit = [&](const char* prefix, auto& c) {
    const std::string pre(prefix);
    const std::string sinus = pre + ".sinus", artery = pre + ".artery", veins = pre + ".veins";
    v.number(sinus, "R_mmHg_s_per_ml", c.sinus.R_mmHg_s_per_ml, "mmHg s/ml", nonneg);
    v.number(sinus, "C_ml_per_mmHg", c.sinus.C_ml_per_mmHg, "ml/mmHg", pos);
    v.number(sinus, "L_mmHg_s2_per_ml", c.sinus.L_mmHg_s2_per_ml, "mmHg s^2/ml", pos);
    v.number(artery, "R_mmHg_s_per_ml", c.artery.R_mmHg_s_per_ml, "mmHg s/ml", nonneg);
    v.number(artery, "C_ml_per_mmHg", c.artery.C_ml_per_mmHg, "ml/mmHg", pos);
    v.number(artery, "L_mmHg_s2_per_ml", c.artery.L_mmHg_s2_per_ml, "mmHg s^2/ml", pos);
    v.number(pre, "arterioles_R_mmHg_s_per_ml", c.arterioles_R_mmHg_s_per_ml, "mmHg s/ml", nonneg);
    v.number(pre, "capillaries_R_mmHg_s_per_ml", c.capillaries_R_mmHg_s_per_ml, "mmHg s/ml",
             nonneg);
    v.number(veins, "R_mmHg_s_per_ml", c.veins.R_mmHg_s_per_ml, "mmHg s/ml", pos);
    v.number(veins, "C_ml_per_mmHg", c.veins.C_ml_per_mmHg, "ml/mmHg", pos);
  };
  circuit("systemic", p.systemic);
  circuit("pulmonary", p.pulmonary);

  v.choice("rhythm", "kind", p.rhythm.kind, kRhythmKinds);
  v.number("rhythm", "hr_bpm", p.rhythm.hr_bpm, "bpm", Range::closed(20, 250));
  v.number("rhythm", "af_cv", p.rhythm.af_cv, "1", Range{0, 1, true, true});
  v.number("rhythm", "af_gamma_slope_per_s2", p.rhythm.af_gamma_slope_per_s2, "1/s^2", Range{});
  v.number("rhythm", "af_gamma_intercept_per_s", p.rhythm.af_gamma_intercept_per_s, "1/s", Range{});
  v.choice("rhythm", "af_law", p.rhythm.af_law, kAfRrLaws);
  v.number("rhythm", "af_gamma_constant_per_s", p.rhythm.af_gamma_constant_per_s, "1/s",
           Range::positive());
  v.number("rhythm", "af_exponential_variance_share", p.rhythm.af_exponential_variance_share, "1",
           Range{0, 1, true, false});
  v.number("rhythm", "nsr_cv", p.rhythm.nsr_cv, "1", Range{0, 1, false, true});
  v.number("rhythm", "rr_min_s", p.rhythm.rr_min_s, "s", Range{0, 2, false, true});
  v.text("rhythm", "rr_file", p.rhythm.rr_file, TextKind::path);
  v.text("rhythm", "rr_column", p.rhythm.rr_column, TextKind::plain);
  v.choice("rhythm", "rr_unit", p.rhythm.rr_unit, kRrUnits);

  v.choice("contractility", "modulation", p.contractility.modulation, kModulations);
  v.number("contractility", "ratio_coefficient_mmHg_per_ml",
           p.contractility.ratio_coefficient_mmHg_per_ml, "mmHg/ml", Range{});
  v.number("contractility", "offset_mmHg_per_ml", p.contractility.offset_mmHg_per_ml, "mmHg/ml",
           Range{});

  auto& ic = p.initial;
  v.number("initial", "V_la_ml", ic.V_la_ml, "ml", nonneg);
  v.number("initial", "V_lv_ml", ic.V_lv_ml, "ml", nonneg);
  v.number("initial", "V_ra_ml", ic.V_ra_ml, "ml", nonneg);
  v.number("initial", "V_rv_ml", ic.V_rv_ml, "ml", nonneg);
  v.number("initial", "P_sas_mmHg", ic.P_sas_mmHg, "mmHg", Range::closed(-50, 400));
  v.number("initial", "P_sat_mmHg", ic.P_sat_mmHg, "mmHg", Range::closed(-50, 400));
  v.number("initial", "P_svn_mmHg", ic.P_svn_mmHg, "mmHg", Range::closed(-50, 400));
  v.number("initial", "P_pas_mmHg", ic.P_pas_mmHg, "mmHg", Range::closed(-50, 400));
  v.number("initial", "P_pat_mmHg", ic.P_pat_mmHg, "mmHg", Range::closed(-50, 400));
  v.number("initial", "P_pvn_mmHg", ic.P_pvn_mmHg, "mmHg", Range::closed(-50, 400));

  v.choice("solver", "method", p.solver.method, kSolverMethods);
  v.number("solver", "rtol", p.solver.rtol, "1", Range{0, 1e-2, true, false});
  v.number("solver", "atol", p.solver.atol, "1", Range{0, 1, true, false});
  v.number("solver", "max_step_s", p.solver.max_step_s, "s", Range::closed(0, 10));
  v.integer("solver", "max_steps_per_beat", p.solver.max_steps_per_beat, "1",
            Range::closed(100, 1e9));
  v.choice("solver", "jacobian", p.solver.jacobian, kJacobianMethods);
  // After every plain solver key: TOML output cannot return to [solver] after this table.
  auto& sc = p.solver.state_scale;
  v.number("solver.state_scale", "volume_ml", sc.volume_ml, "ml", Range::positive());
  v.number("solver.state_scale", "pressure_mmHg", sc.pressure_mmHg, "mmHg", Range::positive());
  v.number("solver.state_scale", "flow_ml_per_s", sc.flow_ml_per_s, "ml/s", Range::positive());
  v.number("solver.state_scale", "angle_rad", sc.angle_rad, "rad", Range::positive());
  v.number("solver.state_scale", "angular_velocity_rad_per_s", sc.angular_velocity_rad_per_s,
           "rad/s", Range::positive());

  v.integer("simulation", "beats", p.simulation.beats, "1", Range::closed(1, 1e8));
  v.integer("simulation", "transient_beats", p.simulation.transient_beats, "1",
            Range::closed(0, 1e6));
  v.seed("simulation", "seed", p.simulation.seed);
  v.choice("simulation", "closure", p.simulation.closure, kClosures);
  v.choice("simulation", "end_diastole", p.simulation.end_diastole, kEndDiastolePairings);
  v.number("simulation", "steady_state_tolerance", p.simulation.steady_state_tolerance, "1",
           Range{0, 1, true, false});
}

}  // namespace afsim
