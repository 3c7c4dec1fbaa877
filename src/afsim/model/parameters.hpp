#pragma once
// The complete, resolved parameter set of one simulation.
//
// Every value carries its unit in its name. Values are never defaulted in code:
// they come from a preset file (presets/*.toml) or a user config layered on one,
// through the schema in model/parameter_schema.hpp, which is the single list of
// keys, units and admissible ranges.
#include <cstdint>
#include <memory>
#include <string>

#include "afsim/model/parameter_choices.hpp"

namespace afsim {

struct RrSeries;  // rhythm/rr_series.hpp: the intervals of a recorded RR file

/// Time-varying elastance chamber: P = p0 + (E_passive + E_active * e(t)) * (V - V0).
struct ChamberParameters {
  double E_active_mmHg_per_ml = 0;   ///< active amplitude E_A (E_max = E_A + E_B)
  double E_passive_mmHg_per_ml = 0;  ///< baseline (minimum) elastance E_B
  double V0_ml = 0;                  ///< unstressed volume
};

/// Korakianitis-Shi dynamic valve (docs/model.md section 3).
struct ValveParameters {
  double CQ_ml_per_s_per_sqrt_mmHg = 0;  ///< flow coefficient
  double Kp_rad_per_s2_per_mmHg = 0;     ///< pressure force
  double Kf_per_s = 0;                   ///< friction
  double Kb_rad_per_s_per_ml = 0;        ///< flow drag ("blood motion")
  double Kv_rad_per_s_per_ml = 0;        ///< downstream vortex (forward flow only)
  double theta_min_deg = 0;              ///< closed stop
  double theta_max_deg = 0;              ///< open stop
};

/// R-L-C vessel segment (sinus, artery): C dP/dt = Qin - Q, L dQ/dt = P - Pdown - R Q.
struct RlcParameters {
  double R_mmHg_s_per_ml = 0;
  double C_ml_per_mmHg = 0;
  double L_mmHg_s2_per_ml = 0;
};

/// R-C vessel segment (veins): C dP/dt = Qin - Q, Q = (P - Pdown) / R.
struct RcParameters {
  double R_mmHg_s_per_ml = 0;
  double C_ml_per_mmHg = 0;
};

/// One circulation (systemic or pulmonary): sinus, artery, arterioles, capillaries, veins.
struct CircuitParameters {
  RlcParameters sinus;
  RlcParameters artery;
  double arterioles_R_mmHg_s_per_ml = 0;
  double capillaries_R_mmHg_s_per_ml = 0;
  RcParameters veins;
};

struct HeartParameters {
  ChamberParameters la, lv, ra, rv;
  double pressure_offset_mmHg = 0;  ///< p0 of P = p0 + E(V - V0); 0 (Scarsoglio) or 1 (KS)
};

struct ValveSetParameters {
  ValveModel model = ValveModel::dynamic;
  double sqrt_regularisation_dP_mmHg = 0;  ///< see model/valve.hpp
  ValveParameters mitral, aortic, tricuspid, pulmonary;
};

/// Ventricular and atrial activation timing (docs/model.md section 2).
struct ActivationParameters {
  double T_vcp_at_1s_s = 0;  ///< ventricular contraction duration at RR = 1 s
  double T_vrp_at_1s_s = 0;  ///< ventricular relaxation duration at RR = 1 s
  SystoleScaling systole_scaling = SystoleScaling::sqrt_rr;
  bool atria_active = false;            ///< false: passive atria (AF), E = E_passive
  double atrial_onset_fraction = 0;     ///< atrial bump start, fraction of RR
  double atrial_duration_fraction = 0;  ///< atrial bump width, fraction of RR
};

/// Beat-to-beat RR process (docs/model.md section 7).
struct RhythmParameters {
  RhythmKind kind = RhythmKind::af;
  double hr_bpm = 0;                 ///< mean heart rate; mean RR = 60 / hr
  double af_cv = 0;                  ///< AF coefficient of variation sigma/mu of RR
  double af_gamma_slope_per_s2 = 0;  ///< gamma = slope * mu + intercept
  double af_gamma_intercept_per_s = 0;
  AfRrLaw af_law = AfRrLaw::scarsoglio2014;  ///< mean RR and cv -> EMG (rhythm/af_rr_law.hpp)
  double af_gamma_constant_per_s = 0;        ///< gamma of af_law = constant_gamma
  double af_exponential_variance_share = 0;  ///< (1/gamma^2)/sigma^2 of exponential_share
  double nsr_cv = 0;                         ///< NSR Gaussian RR sigma/mu
  double rr_min_s = 0;  ///< draws below this are redrawn (refractory floor; random kinds only)
  /// Recorded rhythm (kind = recorded): the file of RR intervals, "" for none. The loader
  /// resolves it to an absolute path (a relative one against the config file's directory, or
  /// the working directory for --set / --rr-file).
  std::string rr_file;
  std::string rr_column;  ///< CSV column of the intervals; "" = plain text (input/rr_file.hpp)
  RrUnit rr_unit = RrUnit::s;
  /// The intervals of rr_file, read by the config loader when kind = recorded (else null).
  /// With it, hr_bpm = 60 / mean RR and simulation.beats = the number of intervals.
  std::shared_ptr<const RrSeries> recorded;
};

/// E_max(n) = a * RR_{n-1}/RR_{n-2} + b (docs/model.md section 8).
struct ContractilityParameters {
  ContractilityModulation modulation = ContractilityModulation::none;
  double ratio_coefficient_mmHg_per_ml = 0;  ///< a = 0.59
  double offset_mmHg_per_ml = 0;             ///< b = 0.91
};

/// Initial state. Flows start at 0, valves at theta_min, so these fix the blood volume.
struct InitialConditions {
  double V_la_ml = 0, V_lv_ml = 0, V_ra_ml = 0, V_rv_ml = 0;
  double P_sas_mmHg = 0, P_sat_mmHg = 0, P_svn_mmHg = 0;
  double P_pas_mmHg = 0, P_pat_mmHg = 0, P_pvn_mmHg = 0;
};

/// Typical magnitude of each kind of state. The absolute tolerance of a state is
/// solver.atol times its kind's scale, so one dimensionless atol means the same fraction of
/// a volume, a pressure, a flow or a leaflet angle.
struct StateScales {
  double volume_ml = 1;
  double pressure_mmHg = 1;
  double flow_ml_per_s = 1;
  double angle_rad = 1;
  double angular_velocity_rad_per_s = 1;
};

struct SolverParameters {
  SolverMethod method = SolverMethod::cvodes;
  double rtol = 0;
  double atol = 0;  ///< absolute tolerance relative to state_scale (dimensionless)
  StateScales state_scale;
  double max_step_s = 0;  ///< 0: unlimited
  std::int64_t max_steps_per_beat = 0;
  JacobianMethod jacobian = JacobianMethod::analytic;
};

struct SimulationParameters {
  std::int64_t beats = 0;            ///< beats collected into statistics
  std::int64_t transient_beats = 0;  ///< beats simulated and discarded first
  std::uint64_t seed = 0;
  ClosureDefinition closure = ClosureDefinition::angle;
  EndDiastolePairing end_diastole = EndDiastolePairing::following;
  double steady_state_tolerance = 0;  ///< relative beat-to-beat change that counts as periodic
};

struct Parameters {
  /// The set's name, for provenance: the config's `name` key, else the preset it is based on,
  /// else the config file's path (output files call it "preset").
  std::string name;
  HeartParameters heart;
  ValveSetParameters valves;
  CircuitParameters systemic, pulmonary;
  ActivationParameters activation;
  RhythmParameters rhythm;
  ContractilityParameters contractility;
  InitialConditions initial;
  SolverParameters solver;
  SimulationParameters simulation;
};

}  // namespace afsim
