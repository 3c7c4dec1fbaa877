#include "afsim/analysis/beat_recorder.hpp"

#include <algorithm>

namespace afsim {

namespace {
constexpr std::size_t kEventAorticDp = 0;
constexpr std::size_t kEventMitralDp = 1;
constexpr std::size_t kEventFirstExtremum = 2;
constexpr std::size_t kIntegrandPdV = 2 * kSignalCount;
// Through an open valve dP ~ Q|Q| touches zero quadratically, so the computed difference
// P_up - P_down is exactly 0.0 over a band of ~1e-9 s and a root solver would see a zero "at and
// very near" the root. A tiny offset that is not a multiple of the pressures' ulp moves the
// crossing off that band; the time shift is below a microsecond.
constexpr double kFlowEventOffset_mmHg = 1e-10;
// As above: dP_lv/dt is exactly 0 while both ideal valves are shut and the ventricle is relaxed.
constexpr double kExtremumEventOffset = 1e-10;
}  // namespace

LeftHeartSnapshot left_heart_snapshot(double t_s, const double* y, const AlgebraicQuantities& d) {
  return {t_s, d.P_la, y[state::V_la], d.P_lv, y[state::V_lv]};
}

BeatRecorder::BeatRecorder(ClosureDefinition closure, EndDiastolePairing end_diastole)
    : closure_(closure), end_diastole_(end_diastole) {}

void BeatRecorder::event_functions(const double* y, const AlgebraicQuantities& d, double* g) {
  g[kEventAorticDp] = d.dP[static_cast<std::size_t>(ValveId::aortic)] + kFlowEventOffset_mmHg;
  g[kEventMitralDp] = d.dP[static_cast<std::size_t>(ValveId::mitral)] + kFlowEventOffset_mmHg;
  g[kEventFirstExtremum] = d.dP_lv_dt + kExtremumEventOffset;
  g[kEventFirstExtremum + 1] = d.Q_ao - y[state::Q_sas] + kExtremumEventOffset;
  g[kEventFirstExtremum + 2] = d.Q_po - y[state::Q_pas] + kExtremumEventOffset;
}

void BeatRecorder::integrands(const double* y, const AlgebraicQuantities& d, double* q) {
  const std::array<double, kSignalCount> v = {d.P_la,         y[state::V_la],  d.P_lv,
                                              y[state::V_lv], y[state::P_sas], y[state::P_pas],
                                              y[state::P_pvn]};
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    q[2 * s] = v[s];
    q[2 * s + 1] = v[s] * v[s];
  }
  q[kIntegrandPdV] = d.P_lv * (d.Q_mi - d.Q_ao);
}

void BeatRecorder::begin_beat(double onset_s, double rr_s, const double* y,
                              const AlgebraicQuantities& d) {
  current_ = BeatMeasurements{};
  current_.onset_s = onset_s;
  current_.rr_s = rr_s;
  current_.P_lv_max_mmHg = current_.P_lv_min_mmHg = d.P_lv;
  current_.P_sas_max_mmHg = current_.P_sas_min_mmHg = y[state::P_sas];
  current_.P_pas_max_mmHg = current_.P_pas_min_mmHg = y[state::P_pas];
}

void BeatRecorder::add_integrals(const double* q) {
  for (std::size_t s = 0; s < kSignalCount; ++s) {
    current_.integral_x[s] += q[2 * s];
    current_.integral_x2[s] += q[2 * s + 1];
  }
  current_.integral_P_lv_dV_mmHg_ml += q[kIntegrandPdV];
}

void BeatRecorder::aortic_closure(const LeftHeartSnapshot& s) {
  // The closure ends the ejection in progress, which may belong to the awaiting beat.
  BeatMeasurements* m = ejection_ == Ejection::of_current_beat    ? &current_
                        : ejection_ == Ejection::of_awaiting_beat ? &awaiting_
                                                                  : nullptr;
  if (!m) return;
  m->end_systole = s;
  m->has_end_systole = true;
}

void BeatRecorder::leaflet_closed(ValveId valve, double t_s, const double* y,
                                  const AlgebraicQuantities& d) {
  if (closure_ != ClosureDefinition::angle) return;
  if (valve == ValveId::aortic) {
    aortic_closure(left_heart_snapshot(t_s, y, d));
  } else if (valve == ValveId::mitral) {
    last_mitral_closure_ = left_heart_snapshot(t_s, y, d);
    has_mitral_closure_ = true;
  }
}

void BeatRecorder::update_extrema(const double* y, const AlgebraicQuantities& d) {
  BeatMeasurements& m = current_;
  m.P_lv_max_mmHg = std::max(m.P_lv_max_mmHg, d.P_lv);
  m.P_lv_min_mmHg = std::min(m.P_lv_min_mmHg, d.P_lv);
  m.P_sas_max_mmHg = std::max(m.P_sas_max_mmHg, y[state::P_sas]);
  m.P_sas_min_mmHg = std::min(m.P_sas_min_mmHg, y[state::P_sas]);
  m.P_pas_max_mmHg = std::max(m.P_pas_max_mmHg, y[state::P_pas]);
  m.P_pas_min_mmHg = std::min(m.P_pas_min_mmHg, y[state::P_pas]);
}

void BeatRecorder::events(const int* r, double t_s, const double* y, const AlgebraicQuantities& d,
                          std::vector<BeatMeasurements>& completed) {
  const bool by_flow = closure_ == ClosureDefinition::flow;
  bool awaiting_done = false;
  const int ao = r[kEventAorticDp];
  if (ao > 0 && ejection_ != Ejection::of_current_beat) {
    // The last mitral closure before this ejection ends the previous beat's filling.
    if (end_diastole_ == EndDiastolePairing::following) {
      if (ejection_ == Ejection::of_awaiting_beat) {
        awaiting_.end_diastole = last_mitral_closure_;
        awaiting_.has_end_diastole = has_mitral_closure_;
      }
    } else {
      current_.end_diastole = last_mitral_closure_;
      current_.has_end_diastole = has_mitral_closure_;
    }
    // A closure ends one filling: the next opening needs a closure of its own (without one,
    // the filling it would end did not end with a closure, and that beat has no end-diastole).
    has_mitral_closure_ = false;
    if (ejection_ == Ejection::of_awaiting_beat) awaiting_done = true;
    ejection_ = Ejection::of_current_beat;
  } else if (ao < 0 && by_flow) {
    aortic_closure(left_heart_snapshot(t_s, y, d));
  }
  if (r[kEventMitralDp] < 0 && by_flow) {
    last_mitral_closure_ = left_heart_snapshot(t_s, y, d);
    has_mitral_closure_ = true;
  }
  if (r[kEventFirstExtremum] != 0 || r[kEventFirstExtremum + 1] != 0 ||
      r[kEventFirstExtremum + 2] != 0)
    update_extrema(y, d);
  if (awaiting_done && has_awaiting_) {
    completed.push_back(awaiting_);
    has_awaiting_ = false;
  }
}

void BeatRecorder::end_beat(const double* y, const AlgebraicQuantities& d,
                            std::vector<BeatMeasurements>& completed) {
  update_extrema(y, d);
  if (has_awaiting_) {
    completed.push_back(awaiting_);
    has_awaiting_ = false;
    if (ejection_ == Ejection::of_awaiting_beat) ejection_ = Ejection::none;
  }
  if (ejection_ == Ejection::of_current_beat) {
    awaiting_ = current_;
    has_awaiting_ = true;
    ejection_ = Ejection::of_awaiting_beat;
  } else {
    completed.push_back(current_);
  }
}

void BeatRecorder::finish(std::vector<BeatMeasurements>& completed) {
  if (has_awaiting_) completed.push_back(awaiting_);
  has_awaiting_ = false;
  ejection_ = Ejection::none;
}

}  // namespace afsim
