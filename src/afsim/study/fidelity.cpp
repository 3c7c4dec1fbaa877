#include "afsim/study/fidelity.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "afsim/output/paper_number.hpp"

namespace afsim {

namespace {
int sign_of(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

double pct(double ours, double ref) { return (ours - ref) / std::fabs(ref) * 100.0; }

std::string signed_pct(double v, int decimals = 1) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os << std::showpos << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

std::string hr_label(double hr) {
  std::ostringstream os;
  os << hr;
  return os.str();
}
}  // namespace

std::string FidelityReport::summary_line() const {
  std::ostringstream os;
  const auto rates = [](const std::vector<double>& hrs) {
    std::ostringstream r;
    for (std::size_t i = 0; i < hrs.size(); ++i)
      r << (i == 0 ? "" : i + 1 == hrs.size() ? " and " : ", ") << hrs[i];
    r << " bpm";
    return r.str();
  };
  if (compared_hr_bpm.empty())
    return "nothing to compare: the paper has " + rates(paper_hr_bpm) + " only, not " +
           rates(uncompared_hr_bpm);
  if (!uncompared_hr_bpm.empty())
    os << "at " << rates(compared_hr_bpm) << " (the paper has no " << rates(uncompared_hr_bpm)
       << "): ";
  if (trends_total == 0) {
    os << means_ok << "/" << means_total << " means within " << targets.mean_pct << " %, " << sds_ok
       << "/" << sds_total << " SDs within " << targets.sd_pct
       << " %; trends and bold classes need " << rates({paper_hr_bpm.front(), paper_hr_bpm.back()});
    return os.str();
  }
  os << means_ok << "/" << means_total << " means within " << targets.mean_pct << " %, " << sds_ok
     << "/" << sds_total << " SDs within " << targets.sd_pct << " %, " << trends_ok << "/"
     << trends_total << " trends agree, " << bold_ok << "/" << bold_total << " bold classes agree";
  return os.str();
}

FidelityReport compare_with_reference(const Table1& ours, const Table1& paper,
                                      const FidelityTargets& targets) {
  FidelityReport rep;
  rep.targets = targets;
  // Columns present in both tables, in the paper's order.
  std::vector<std::pair<int, int>> cols;  // (paper column, afsim column)
  for (std::size_t c = 0; c < paper.heart_rates_bpm.size(); ++c) {
    const int o = ours.column_of(paper.heart_rates_bpm[c]);
    if (o >= 0) cols.emplace_back(static_cast<int>(c), o);
  }
  rep.paper_hr_bpm = paper.heart_rates_bpm;
  for (const auto& [pc, oc] : cols) rep.compared_hr_bpm.push_back(paper.heart_rates_bpm[pc]);
  for (const double hr : ours.heart_rates_bpm)
    if (paper.column_of(hr) < 0) rep.uncompared_hr_bpm.push_back(hr);
  const bool trend_possible = !paper.heart_rates_bpm.empty() &&
                              ours.column_of(paper.heart_rates_bpm.front()) >= 0 &&
                              ours.column_of(paper.heart_rates_bpm.back()) >= 0;
  for (const auto& pr : paper.rows) {
    const Table1Row* orow = ours.find(pr.key);
    if (!orow) continue;
    FidelityRow row;
    row.key = pr.key;
    row.unit = pr.unit;
    for (const auto& [pc, oc] : cols) {
      FidelityCell cell;
      cell.hr_bpm = paper.heart_rates_bpm[pc];
      cell.paper_mean = pr.mean[pc];
      cell.afsim_mean = orow->mean[oc];
      cell.mean_diff_pct = pct(cell.afsim_mean, cell.paper_mean);
      cell.paper_sd = pr.sd[pc];
      cell.afsim_sd = orow->sd[oc];
      cell.sd_diff_pct = pct(cell.afsim_sd, cell.paper_sd);
      cell.mean_ok = std::fabs(cell.mean_diff_pct) <= targets.mean_pct;
      cell.sd_ok = std::fabs(cell.sd_diff_pct) <= targets.sd_pct;
      rep.means_total++;
      rep.sds_total++;
      rep.means_ok += cell.mean_ok;
      rep.sds_ok += cell.sd_ok;
      row.cells.push_back(cell);
    }
    if (trend_possible) {
      const int p0 = 0, p1 = static_cast<int>(paper.heart_rates_bpm.size()) - 1;
      const int o0 = ours.column_of(paper.heart_rates_bpm[p0]);
      const int o1 = ours.column_of(paper.heart_rates_bpm[p1]);
      row.has_trend = true;
      row.paper_trend = sign_of(pr.mean[p1] - pr.mean[p0]);
      row.afsim_trend = sign_of(orow->mean[o1] - orow->mean[o0]);
      // Max % variation over the paper's heart rates only, relative to the first.
      std::vector<double> m;
      for (const auto& [pc, oc] : cols) m.push_back(orow->mean[oc]);
      row.afsim_max_var_pct = max_variation_pct(m);
      row.paper_max_var_pct = pr.max_var_pct;
      row.paper_bold = is_bold(pr.max_var_pct);
      row.afsim_bold = is_bold(row.afsim_max_var_pct);
      rep.trends_total++;
      rep.bold_total++;
      rep.trends_ok += row.trend_ok();
      rep.bold_ok += row.bold_ok();
    }
    rep.rows.push_back(std::move(row));
  }
  return rep;
}

std::string format_fidelity_csv(const FidelityReport& r, const std::vector<std::string>& comments) {
  std::ostringstream os;
  for (const auto& c : comments) os << "# " << c << '\n';
  os << "# " << r.summary_line() << '\n';
  os << "key,unit,hr_bpm,paper_mean,afsim_mean,mean_diff_pct,mean_ok,paper_sd,afsim_sd,"
        "sd_diff_pct,sd_ok,paper_trend,afsim_trend,trend_ok,paper_max_var_pct,afsim_max_var_pct,"
        "paper_bold,afsim_bold,bold_ok\n";
  os.precision(6);
  for (const auto& row : r.rows)
    for (const auto& c : row.cells)
      os << row.key << ',' << row.unit << ',' << c.hr_bpm << ',' << c.paper_mean << ','
         << c.afsim_mean << ',' << c.mean_diff_pct << ',' << c.mean_ok << ',' << c.paper_sd << ','
         << c.afsim_sd << ',' << c.sd_diff_pct << ',' << c.sd_ok << ',' << row.paper_trend << ','
         << row.afsim_trend << ',' << row.trend_ok() << ',' << row.paper_max_var_pct << ','
         << row.afsim_max_var_pct << ',' << row.paper_bold << ',' << row.afsim_bold << ','
         << row.bold_ok() << '\n';
  return os.str();
}

std::string format_fidelity_md(const FidelityReport& r, const std::vector<std::string>& preamble) {
  std::ostringstream os;
  os << "# Fidelity against Anselmino et al. 2015, Table 1\n\n";
  os << "**" << r.summary_line() << "**\n\n";
  for (const auto& p : preamble) os << p << "  \n";
  os << "\nEach cell: afsim mean (paper mean, % difference) and afsim SD / paper SD. "
        "A cell is marked ✗ where the mean differs by more than "
     << r.targets.mean_pct << " % or the SD by more than " << r.targets.sd_pct << " %.\n\n";
  os << "| index | unit |";
  if (!r.rows.empty())
    for (const auto& c : r.rows.front().cells) os << ' ' << hr_label(c.hr_bpm) << " bpm |";
  os << " max var % afsim (paper) | trend | bold |\n|---|---|";
  if (!r.rows.empty())
    for (std::size_t i = 0; i < r.rows.front().cells.size(); ++i) os << "---|";
  os << "---|---|---|\n";
  for (const auto& row : r.rows) {
    os << "| " << row.key << " | " << row.unit << " |";
    for (const auto& c : row.cells) {
      os << ' ' << paper_number(c.afsim_mean) << " (" << paper_number(c.paper_mean) << ", "
         << signed_pct(c.mean_diff_pct) << " %)" << (c.mean_ok ? "" : " ✗") << "<br>SD "
         << paper_number(c.afsim_sd) << " / " << paper_number(c.paper_sd) << (c.sd_ok ? "" : " ✗")
         << " |";
    }
    if (row.has_trend) {
      os << ' ' << signed_pct(row.afsim_max_var_pct, 0) << " ("
         << signed_pct(row.paper_max_var_pct, 0) << ") | " << (row.trend_ok() ? "✓" : "✗") << " | "
         << (row.bold_ok() ? "✓" : "✗") << " |\n";
    } else {
      os << " n/a | n/a | n/a |\n";
    }
  }
  return os.str();
}

std::string format_table1_md(const Table1& t, const std::vector<std::string>& preamble) {
  std::ostringstream os;
  os << "# Table 1: mean ± SD of the hemodynamic indexes by heart rate\n\n";
  for (const auto& p : preamble) os << p << "  \n";
  os << "\n| Parameter |";
  for (double hr : t.heart_rates_bpm) os << ' ' << hr_label(hr) << " bpm |";
  os << " Maximum % variation |\n|---|";
  for (std::size_t i = 0; i < t.heart_rates_bpm.size(); ++i) os << "---|";
  os << "---|\n";
  for (const auto& r : t.rows) {
    const bool bold = is_bold(r.max_var_pct);
    const std::string b = bold ? "**" : "";
    os << "| " << b << r.key << " [" << r.unit << "]" << b << " |";
    for (std::size_t i = 0; i < r.mean.size(); ++i)
      os << ' ' << paper_number(r.mean[i]) << " ± " << paper_number(r.sd[i]) << " |";
    os << ' ' << b << signed_pct(r.max_var_pct, 0) << b << " |\n";
  }
  os << "\nRows in bold: |maximum % variation| > 15 % relative to the first heart rate "
        "(the paper's criterion).\n";
  return os.str();
}

}  // namespace afsim
