#include "bondline/runner/run_index.hpp"

#include <cstdio>
#include <fstream>
#include <string_view>

namespace bondline::runner {

std::string htmlEscaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string number(double value, const char* format = "%.4g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

bool endsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// One table: a header row, then the rows, each cell escaped already.
std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string html = "<table><tr>";
  for (const std::string& cell : header) html += "<th>" + htmlEscaped(cell) + "</th>";
  html += "</tr>\n";
  for (const auto& row : rows) {
    html += "<tr>";
    for (const std::string& cell : row) html += "<td>" + cell + "</td>";
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

std::string missionsSection(const RunReport& report) {
  if (report.missions.empty()) return {};
  std::vector<std::vector<std::string>> rows;
  for (const MissionRunReport& mission : report.missions) {
    std::string phases;
    for (const PhaseSpan& phase : mission.phases) {
      phases += htmlEscaped(phase.name) + " " + number(phase.start_s, "%.1f") + "&ndash;" + number(phase.end_s, "%.1f") + " s<br>";
    }
    rows.push_back({htmlEscaped(mission.id), htmlEscaped(mission.outcome) + (mission.reason.empty() ? "" : ": " + htmlEscaped(mission.reason)),
                    htmlEscaped(mission.bond) + (mission.bond_reason.empty() ? "" : " (" + htmlEscaped(mission.bond_reason) + ")"),
                    number(1e3 * mission.placement_error_m, "%.2f"), number(1e3 * mission.placement_depth_m, "%.3f"),
                    number(mission.orientation_dot, "%.6f"),
                    number(mission.cure.force_mean_n, "%.3f") + " &plusmn; " + number(mission.cure.force_std_n, "%.3f"),
                    number(mission.cure.force_error_pct, "%+.2f"), number(mission.cure.cure_s, "%.0f"),
                    number(mission.max_impact_n, "%.1f"), std::to_string(mission.cure.contact_lost_count), phases});
  }
  return "<h2>Missions</h2>\n" +
         table({"mission", "outcome", "bond", "placement mm", "depth mm", "orientation", "cure force N", "force error %",
                "cure s", "max impact N", "contact lost", "phases"},
               rows);
}

std::string vehiclesSection(const RunReport& report) {
  std::vector<std::vector<std::string>> rows;
  for (const VehicleReport& vehicle : report.vehicles) {
    rows.push_back({htmlEscaped(vehicle.id), htmlEscaped(vehicle.type), htmlEscaped(vehicle.final_phase),
                    number(vehicle.tracking_rms_m, "%.3f"), number(vehicle.max_tilt_rad, "%.3f"),
                    number(vehicle.energy_j, "%.0f"), number(vehicle.remaining_flight_time_s, "%.0f"),
                    std::to_string(vehicle.collisions), number(vehicle.agent_tick_wall_us.p99_us, "%.0f"),
                    number(vehicle.agent_tick_wall_us.max_us, "%.0f")});
  }
  std::string html = "<h2>Vehicles</h2>\n" + table({"vehicle", "type", "final phase", "tracking rms m", "max tilt rad",
                                                     "energy J", "flight left s", "collisions", "tick p99 µs",
                                                     "tick max µs"},
                                                    rows);
  for (const VehicleReport& vehicle : report.vehicles) {
    if (!vehicle.contact || !vehicle.contact->contact_made) continue;
    const ContactReport& contact = *vehicle.contact;
    html += "<h3>Contact of " + htmlEscaped(vehicle.id) + " on " + htmlEscaped(contact.surface) + "</h3>\n" +
            table({"force N", "held s", "error %", "std N", "settling s", "overshoot %", "contact lost", "orientation",
                   "placement m"},
                  {{number(contact.force_ref_n, "%.2f"), number(contact.hold_s, "%.0f"),
                    number(contact.force_mean_error_pct, "%.3f"), number(contact.force_std_n, "%.4f"),
                    number(contact.settling_time_s, "%.2f"), number(contact.overshoot_pct, "%.1f"),
                    std::to_string(contact.contact_lost_count), number(contact.orientation_dot, "%.5f"),
                    number(contact.contact_point_error_m, "%.4f")}});
  }
  return html;
}

std::string detectionSection(const RunReport& report) {
  if (!report.detection) return {};
  const DetectionReport& detection = *report.detection;
  return "<h2>Detection (" + htmlEscaped(detection.vehicle_id) + ")</h2>\n" +
         table({"frames", "detected", "locked", "lock time s", "RMSE mm", "normal error °"},
               {{std::to_string(detection.frames), std::to_string(detection.detected_frames),
                 detection.locked ? "yes" : "no", number(detection.lock_time_s, "%.2f"),
                 detection.rmse_m ? number(1e3 * *detection.rmse_m, "%.2f") : "&ndash;",
                 detection.normal_error_deg ? number(*detection.normal_error_deg, "%.2f") : "&ndash;"}});
}

// The point's contact: the first vehicle that made one.
const ContactReport* contactOf(const RunReport& report) {
  for (const VehicleReport& vehicle : report.vehicles) {
    if (vehicle.contact && vehicle.contact->contact_made) return &*vehicle.contact;
  }
  return nullptr;
}

// "1.02e+04 (true 1e+04)", "at least 3.1e+04 (true 1e+05)", or a dash.
std::string stiffnessText(const ContactReport& contact) {
  if (contact.stiffness_estimate_kind.empty()) return "&ndash;";
  const bool bound = contact.stiffness_estimate_kind == "lower_bound";
  return (bound ? "at least " : "") +
         number(bound ? contact.stiffness_lower_bound_n_per_m : contact.stiffness_estimate_n_per_m, "%.3g") +
         " (true " + number(contact.stiffness_true_n_per_m, "%.3g") + ")";
}

std::string writePage(const std::string& directory, const std::string& html) {
  const std::string path = directory + "/index.html";
  std::ofstream file(path);
  file << html;
  file.close();
  return file ? path : std::string();
}

// The page up to the heading: title, the one style sheet, "<scenario>: <outcome>".
std::string pageStart(const std::string& title, const std::string& heading, const std::string& outcome) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + htmlEscaped(title) +
         "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:80em}table{border-collapse:collapse;"
         "margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;vertical-align:top}"
         "th{background:#eee}td:last-child{white-space:nowrap}.completed{color:#176d1c}.failed{color:#a01010}img{max-width:100%;border:1px solid #ddd}"
         "</style></head><body>\n<h1>" +
         htmlEscaped(heading) + ": <span class=\"" + htmlEscaped(outcome) + "\">" + htmlEscaped(outcome) + "</span></h1>\n";
}

// Every PNG inline, then a link to `summary_json` and to every file.
std::string plotsAndData(const std::vector<std::string>& files, const std::string& summary_json) {
  std::string plots;
  std::string links;
  for (const std::string& file : files) {
    const std::string name = htmlEscaped(file);
    if (endsWith(file, ".png")) plots += "<figure><img src=\"" + name + "\" alt=\"" + name + "\"><figcaption>" + name + "</figcaption></figure>\n";
    links += "<li><a href=\"" + name + "\">" + name + "</a></li>\n";
  }
  std::string html = plots.empty() ? std::string() : "<h2>Plots</h2>\n" + plots;
  return html + "<h2>Data</h2>\n<ul>\n<li><a href=\"" + htmlEscaped(summary_json) + "\">" + htmlEscaped(summary_json) +
         "</a> (this summary as JSON)</li>\n" + links + "</ul>\n";
}

}  // namespace

std::string runIndexHtml(const RunReport& report) {
  std::string html = pageStart(report.scenario + " run", report.scenario, report.outcome);
  if (!report.reason.empty()) html += "<p>" + htmlEscaped(report.reason) + "</p>\n";
  html += "<p>" + number(report.sim_time_s, "%.1f") + " s simulated in " + number(report.wall_time_s, "%.2f") +
          " s of wall time (" + number(report.real_time_factor, "%.0f") + "&times; real time).</p>\n";
  html += missionsSection(report) + vehiclesSection(report) + detectionSection(report);
  return html + plotsAndData(report.files, "run.json") + "</body></html>\n";
}

std::string writeRunIndex(const std::string& directory, const RunReport& report) {
  return writePage(directory, runIndexHtml(report));
}

std::string sweepIndexHtml(const SweepReport& sweep) {
  std::string html = pageStart(sweep.scenario + " sweep", sweep.scenario, sweep.outcome);
  html += "<p>" + std::to_string(sweep.runs.size()) + " runs sweeping " + htmlEscaped(sweep.parameter) +
          "; each point's own page has its plots, vehicles and files.</p>\n";
  std::vector<std::vector<std::string>> rows;
  for (const SweepRun& run : sweep.runs) {
    const std::string folder = htmlEscaped(run.folder);
    std::string links = "<a href=\"" + folder + "/index.html\">report</a> &middot; <a href=\"" + folder +
                        "/run.json\">run.json</a>";
    for (const std::string& file : run.report.files) {
      if (endsWith(file, ".csv")) links += " &middot; <a href=\"" + folder + "/" + htmlEscaped(file) + "\">" + htmlEscaped(file) + "</a>";
    }
    std::vector<std::string> row = {number(run.value, "%g"),
                                    "<span class=\"" + htmlEscaped(run.report.outcome) + "\">" + htmlEscaped(run.report.outcome) +
                                        "</span>" + (run.report.reason.empty() ? "" : ": " + htmlEscaped(run.report.reason))};
    const ContactReport* contact = contactOf(run.report);
    if (contact != nullptr) {
      row.insert(row.end(), {number(contact->force_mean_error_pct, "%+.2f"), number(contact->force_std_n, "%.3f"),
                             number(contact->settling_time_s, "%.2f"), number(contact->overshoot_pct, "%.1f"),
                             std::to_string(contact->contact_lost_count), number(contact->orientation_dot, "%.5f"),
                             number(1e3 * contact->contact_point_error_m, "%.1f"), stiffnessText(*contact)});
    } else {
      row.insert(row.end(), 8, "&ndash;");
    }
    row.push_back(links);
    rows.push_back(std::move(row));
  }
  html += "<h2>Points</h2>\n" + table({sweep.parameter, "outcome", "force error %", "force std N", "settling s",
                                        "overshoot %", "contact lost", "orientation", "placement mm",
                                        "stiffness measured N/m", "data"},
                                       rows);
  return html + plotsAndData(sweep.files, "sweep.json") + "</body></html>\n";
}

std::string writeSweepIndex(const std::string& directory, const SweepReport& sweep) {
  return writePage(directory, sweepIndexHtml(sweep));
}

}  // namespace bondline::runner
