#include "envelope_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bondline/runner/run_index.hpp"
#include "plot_writer.hpp"

namespace bondline::runner {
namespace {

// The dimensions the tables and heat maps are cut along.
struct Factor {
  const char* name;
  const char* unit;
  TrialDimension value;
  StudyRange range;
  int bins;
  bool logarithmic;
};

std::vector<Factor> factors(const EnvelopeStudyParameters& parameters) {
  return {
      {"face_angle_deg", "deg", [](const EnvelopeTrial& t) { return t.face_angle_deg; }, parameters.face_angle_deg, 6,
       false},
      {"payload_kg", "kg", [](const EnvelopeTrial& t) { return t.payload_kg; }, parameters.payload_kg, 4, false},
      {"force_n", "N", [](const EnvelopeTrial& t) { return t.force_n; }, parameters.force_n, 4, false},
      {"stiffness_log10_n_per_m", "log10 N/m", [](const EnvelopeTrial& t) { return std::log10(t.stiffness_n_per_m); },
       {std::log10(parameters.stiffness_n_per_m.low), std::log10(parameters.stiffness_n_per_m.high)}, 3, true},
      {"damping_log10_n_s_per_m", "log10 N s/m",
       [](const EnvelopeTrial& t) { return std::log10(t.damping_n_s_per_m); },
       {std::log10(parameters.damping_n_s_per_m.low), std::log10(parameters.damping_n_s_per_m.high)}, 3, true},
      {"wind_m_per_s", "m/s", [](const EnvelopeTrial& t) { return t.wind_speed_m_per_s; },
       parameters.wind_speed_m_per_s, 3, false},
      {"gust_m_per_s", "m/s", [](const EnvelopeTrial& t) { return t.gust_standard_deviation_m_per_s; },
       parameters.gust_standard_deviation_m_per_s, 3, false},
  };
}

// A CSV cell: quoted, with inner quotes doubled, when it holds a separator.
std::string csvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

void writeTrialTable(const std::string& directory, const EnvelopeStudyReport& report) {
  std::ofstream csv(directory + "/trials.csv");
  csv.precision(9);
  csv << "trial,seed,face_angle_deg,stiffness_n_per_m,damping_n_s_per_m,payload_kg,wind_m_per_s,wind_direction_rad,"
         "gust_m_per_s,force_n,target_along_m,target_across_m,outcome,bond,mounted,verdict_agrees,placement_error_m,"
         "orientation_dot,force_error_pct,force_mean_n,contact_lost,max_impact_n,real_time_factor,reachable_force_n,"
         "reach_limit,reason\n";
  for (std::size_t k = 0; k < report.trials.size(); ++k) {
    const EnvelopeTrial& t = report.trials[k];
    const EnvelopeTrialResult& r = report.results[k];
    csv << t.index << ',' << t.seed << ',' << t.face_angle_deg << ',' << t.stiffness_n_per_m << ','
        << t.damping_n_s_per_m << ',' << t.payload_kg << ',' << t.wind_speed_m_per_s << ',' << t.wind_direction_rad
        << ',' << t.gust_standard_deviation_m_per_s << ',' << t.force_n << ',' << t.target_offset_along_m << ','
        << t.target_offset_across_m << ',' << r.outcome << ',' << (r.bond.empty() ? "none" : r.bond) << ','
        << (r.mounted() ? 1 : 0) << ',' << (r.falseSuccess() || r.missedSuccess() ? 0 : 1) << ','
        << r.placement_error_m << ',' << r.orientation_dot << ',' << r.force_error_pct << ',' << r.force_mean_n
        << ',' << r.contact_lost_count << ',' << r.max_impact_n << ',' << r.real_time_factor << ','
        << r.reachable_force_n << ',' << csvCell(r.reach_limit) << ',' << csvCell(r.reason) << '\n';
  }
}

struct TableRow {
  std::string factor;
  double low = 0.0, high = 0.0;
  int trials = 0, mounted = 0;
};

std::vector<TableRow> successTable(const EnvelopeStudyParameters& parameters, const EnvelopeStudyReport& report) {
  std::vector<TableRow> rows;
  for (const Factor& factor : factors(parameters)) {
    const std::vector<HeatMapCell> cells = successHeatMap(report.trials, report.results, factor.value, factor.range,
                                                          factor.bins, factor.value, factor.range, 1);
    for (const HeatMapCell& cell : cells) rows.push_back({factor.name, cell.x_low, cell.x_high, cell.trials, cell.mounted});
  }
  return rows;
}

double rate(int mounted, int trials) { return trials > 0 ? 100.0 * mounted / trials : NAN; }

void writeSuccessTable(const std::string& directory, const std::vector<TableRow>& rows) {
  std::ofstream csv(directory + "/success_by_factor.csv");
  csv << "factor,low,high,trials,mounted,success_pct\n";
  for (const TableRow& row : rows) {
    csv << row.factor << ',' << row.low << ',' << row.high << ',' << row.trials << ',' << row.mounted << ','
        << rate(row.mounted, row.trials) << '\n';
  }
}

// A heat map's cells as CSV (cell centres, rate; empty cells NaN) and a
// gnuplot script drawing it with each cell's mounted/trials written on it.
void writeHeatMap(const std::string& directory, const std::string& stem, const Factor& x, const Factor& y,
                  const EnvelopeStudyReport& report, bool write_plots, std::vector<std::string>& written) {
  const std::vector<HeatMapCell> cells =
      successHeatMap(report.trials, report.results, x.value, x.range, x.bins, y.value, y.range, y.bins);
  {
    std::ofstream csv(directory + "/" + stem + ".csv");
    csv << "x_center,y_center,x_low,x_high,y_low,y_high,trials,mounted,success_pct\n";
    for (const HeatMapCell& cell : cells) {
      csv << 0.5 * (cell.x_low + cell.x_high) << ',' << 0.5 * (cell.y_low + cell.y_high) << ',' << cell.x_low << ','
          << cell.x_high << ',' << cell.y_low << ',' << cell.y_high << ',' << cell.trials << ',' << cell.mounted << ','
          << rate(cell.mounted, cell.trials) << '\n';
    }
  }
  written.push_back(stem + ".csv");
  if (!write_plots) return;
  {
    std::ofstream script(directory + "/" + stem + ".gp");
    writeScriptPreamble(script, stem + ".gp", stem + ".png", 900, 650);
    script << "set title 'missions mounted (%), " << x.name << " x " << y.name << "'\n"
           << "set xlabel '" << x.name << " (" << x.unit << ")'\nset ylabel '" << y.name << " (" << y.unit << ")'\n"
           << "set cbrange [0:100]\nset cblabel 'mounted (%)'\nset palette defined (0 '#b2182b', 50 '#fddbc7', 100 "
              "'#2166ac')\nset key off\nset xrange ["
           << x.range.low << ":" << x.range.high << "]\nset yrange [" << y.range.low << ":" << y.range.high << "]\n"
           << "plot '" << stem << ".csv' skip 1 using 3:5:3:4:5:6:9 with boxxyerror fs solid 1.0 lc palette, "
           << "'' skip 1 using 1:2:(column(7) > 0 ? sprintf('%d/%d', column(8), column(7)) : '') with labels\n";
  }
  drawScript(directory, stem + ".gp", stem + ".png", written);
}

void writeStatistics(const std::string& directory, bool write_plots, std::vector<std::string>& written) {
  written.push_back("trials.csv");
  if (!write_plots) return;
  // Placement, orientation and force error of the mounted trials against the face angle.
  std::ofstream script(directory + "/statistics.gp");
  writeScriptPreamble(script, "statistics.gp", "statistics.png", 1500, 500);
  script << "set multiplot layout 1,3 title 'mounted trials against the face angle'\n"
            "set xlabel 'face angle (deg below horizontal)'\nset key off\nset grid\n"
            "set ylabel 'placement error (mm)'\n"
            "plot 'trials.csv' using 3:(column('mounted') == 1 ? 1000 * column('placement_error_m') : NaN) pt 7\n"
            "set ylabel '1 - orientation dot'\nset logscale y\n"
            "plot 'trials.csv' using 3:(column('mounted') == 1 ? 1 - column('orientation_dot') + 1e-9 : NaN) pt 7\n"
            "unset logscale y\nset ylabel 'cure force error (%)'\n"
            "plot 'trials.csv' using 3:(column('mounted') == 1 ? column('force_error_pct') : NaN) pt 7\n"
            "unset multiplot\n";
  script.close();
  drawScript(directory, "statistics.gp", "statistics.png", written);
}

void writeIndex(const std::string& directory, const EnvelopeStudyParameters& parameters,
                const EnvelopeStudyReport& report, const std::vector<TableRow>& rows,
                const std::vector<std::string>& written) {
  const EnvelopeSummary& s = report.summary;
  char line[400];
  std::string html =
      "<!doctype html><html><head><meta charset='utf-8'><title>Envelope study</title><style>body{font-family:sans-serif;"
      "margin:2em}table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 8px;text-align:right}"
      "img{max-width:100%}</style></head><body><h1>Envelope study</h1>\n";
  std::snprintf(line, sizeof line,
                "<p>%d trials, seed %llu, %.0f s of cure each, %.0f s of wall time; %d refused before flying (force "
                "above what the face allows), %d accepted. <b>%d mounted (%.1f %% of the accepted)</b>; the "
                "mission's verdict contradicted the truth %d times (%d false successes).</p>\n",
                s.trials, static_cast<unsigned long long>(parameters.seed), parameters.cure_s, report.wall_time_s,
                s.refused, s.accepted, s.mounted, 100.0 * s.success_rate, s.false_successes + s.missed_successes,
                s.false_successes);
  html += line;
  std::snprintf(line, sizeof line,
                "<p>Mounted trials: placement median %.2f mm, max %.2f mm; orientation at least %.6f; cure force "
                "error mean %.2f %%, max %.2f %%. Largest impact %.1f N.</p>\n",
                1e3 * s.placement_median_m, 1e3 * s.placement_max_m, s.orientation_min, s.force_error_mean_abs_pct,
                s.force_error_max_abs_pct, s.max_impact_n);
  html += line;
  html += "<h2>Success by factor</h2><table><tr><th>factor</th><th>from</th><th>to</th><th>trials</th><th>mounted</th>"
          "<th>%</th></tr>\n";
  for (const TableRow& row : rows) {
    std::snprintf(line, sizeof line, "<tr><td>%s</td><td>%.3g</td><td>%.3g</td><td>%d</td><td>%d</td><td>%.0f</td></tr>\n",
                  row.factor.c_str(), row.low, row.high, row.trials, row.mounted, rate(row.mounted, row.trials));
    html += line;
  }
  html += "</table>\n";
  for (const std::string& file : written) {
    if (file.size() > 4 && file.substr(file.size() - 4) == ".png") html += "<p><img src='" + file + "'></p>\n";
  }
  html += "<h2>Trials not mounted</h2><table><tr><th>trial</th><th>angle</th><th>payload</th><th>force</th>"
          "<th>outcome</th><th>bond</th><th>reason</th></tr>\n";
  for (std::size_t k = 0; k < report.trials.size(); ++k) {
    const EnvelopeTrialResult& r = report.results[k];
    if (r.mounted()) continue;
    const EnvelopeTrial& t = report.trials[k];
    std::snprintf(line, sizeof line,
                  "<tr><td><a href='trials/trial_%04d/'>%d</a></td><td>%.1f</td><td>%.3f</td><td>%.1f</td>", t.index,
                  t.index, t.face_angle_deg, t.payload_kg, t.force_n);
    html += line;
    html += "<td>" + htmlEscaped(r.outcome) + "</td><td>" + htmlEscaped(r.bond) + "</td><td style='text-align:left'>" +
            htmlEscaped(r.reason) + "</td></tr>\n";
  }
  html += "</table><h2>Files</h2><ul>";
  for (const std::string& file : written) html += "<li><a href='" + file + "'>" + file + "</a></li>";
  html += "<li><a href='trials/'>trials/</a>: each trial's scenario.yaml, report.json and log</li></ul></body></html>\n";
  std::ofstream(directory + "/index.html") << html;
}

}  // namespace

std::string envelopeSummaryJson(const EnvelopeStudyParameters& parameters, const EnvelopeStudyReport& report) {
  const EnvelopeSummary& s = report.summary;
  const auto range = [](StudyRange r) { return nlohmann::json::array({r.low, r.high}); };
  nlohmann::json json = {
      {"trials", s.trials},
      {"seed", parameters.seed},
      {"cure_s", parameters.cure_s},
      {"ranges",
       {{"face_angle_deg", range(parameters.face_angle_deg)},
        {"stiffness_n_per_m", range(parameters.stiffness_n_per_m)},
        {"damping_n_s_per_m", range(parameters.damping_n_s_per_m)},
        {"payload_kg", range(parameters.payload_kg)},
        {"wind_m_per_s", range(parameters.wind_speed_m_per_s)},
        {"gust_standard_deviation_m_per_s", range(parameters.gust_standard_deviation_m_per_s)},
        {"force_n", range(parameters.force_n)},
        {"target_offset_m", parameters.target_offset_m}}},
      {"refused", s.refused},
      {"accepted", s.accepted},
      {"mounted", s.mounted},
      {"success_rate", s.success_rate},
      {"false_successes", s.false_successes},
      {"missed_successes", s.missed_successes},
      {"placement_median_m", s.placement_median_m},
      {"placement_max_m", s.placement_max_m},
      {"orientation_min", s.orientation_min},
      {"force_error_mean_abs_pct", s.force_error_mean_abs_pct},
      {"force_error_max_abs_pct", s.force_error_max_abs_pct},
      {"max_impact_n", s.max_impact_n},
      {"real_time_factor_median", s.real_time_factor_median},
      {"wall_time_s", report.wall_time_s},
  };
  nlohmann::json outcomes = nlohmann::json::object();
  for (const EnvelopeTrialResult& result : report.results) {
    outcomes[result.outcome] = outcomes.value(result.outcome, 0) + 1;
  }
  json["outcomes"] = outcomes;
  return json.dump(2);
}

std::vector<std::string> writeEnvelopeOutputs(const std::string& directory, const EnvelopeStudyParameters& parameters,
                                              const EnvelopeStudyReport& report, bool write_plots) {
  std::vector<std::string> written;
  writeTrialTable(directory, report);
  const std::vector<TableRow> rows = successTable(parameters, report);
  writeSuccessTable(directory, rows);
  written.push_back("success_by_factor.csv");
  const std::vector<Factor> all = factors(parameters);
  writeHeatMap(directory, "heat_angle_payload", all[0], all[1], report, write_plots, written);
  writeHeatMap(directory, "heat_angle_force", all[0], all[2], report, write_plots, written);
  writeStatistics(directory, write_plots, written);
  std::ofstream(directory + "/summary.json") << envelopeSummaryJson(parameters, report) << "\n";
  written.push_back("summary.json");
  writeIndex(directory, parameters, report, rows, written);
  written.push_back("index.html");
  return written;
}

}  // namespace bondline::runner
