#include "plot_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace bondline::runner {
namespace {

// Axis-aligned outline of a bridge element in one view (rotation ignored: the
// outline is for orientation, not measurement).
void writeOutline(std::ofstream& script, const BridgeElement& element, int first_axis, int second_axis, int index) {
  const double a0 = element.center[first_axis] - 0.5 * element.size[first_axis];
  const double a1 = element.center[first_axis] + 0.5 * element.size[first_axis];
  const double b0 = element.center[second_axis] - 0.5 * element.size[second_axis];
  const double b1 = element.center[second_axis] + 0.5 * element.size[second_axis];
  script << "set object " << index << " rect from " << a0 << "," << b0 << " to " << a1 << "," << b1
         << " fc rgb '#999999' fs transparent solid 0.25 border lc rgb '#666666' behind\n";
}

// A reference column shown only where the reference is flown (tracking = 1).
std::string reference(const std::string& axis) {
  return "(column('tracking') > 0 ? column('ref_" + axis + "') : NaN)";
}

}  // namespace

bool gnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

void writeScriptPreamble(std::ostream& script, const std::string& script_name, const std::string& image_name,
                         int width, int height) {
  script << "# gnuplot script written by bondline run; re-run with: gnuplot " << script_name << "\n";
  script << "set datafile separator ','\nset terminal pngcairo noenhanced size " << width << "," << height
         << " font ',10'\n";
  script << "set output '" << image_name << "'\n";
}

void drawScript(const std::string& directory, const std::string& script_name, const std::string& image_name,
                std::vector<std::string>& written) {
  written.push_back(script_name);
  if (!gnuplotAvailable()) return;
  const std::string command = "cd '" + directory + "' && gnuplot " + script_name + " >> gnuplot.log 2>&1";
  if (std::system(command.c_str()) == 0) written.push_back(image_name);
}

std::vector<std::string> writeFlightPlots(const std::string& directory, const ScenarioParameters& scenario,
                                          const std::vector<std::string>& vehicle_ids) {
  std::vector<std::string> written;
  const std::string script_path = directory + "/trajectory.gp";
  {
    std::ofstream script(script_path);
    writeScriptPreamble(script, "trajectory.gp", "trajectory.png", 1500, 1000);
    script << "set multiplot layout 2,2 title '" << scenario.name
           << ": trajectories (grey: bridge elements)'\nset key outside bottom\n";
    const auto plotLines = [&](const std::string& x_column, const std::string& y_column, bool with_reference) {
      script << "plot ";
      for (std::size_t i = 0; i < vehicle_ids.size(); ++i) {
        const std::string file = "'telemetry_" + vehicle_ids[i] + ".csv'";
        script << (i ? ", " : "") << file << " using '" << x_column << "':'" << y_column << "' with lines lw 2 title '"
               << vehicle_ids[i] << "'";
        if (with_reference) {
          script << ", " << file << " using '" << x_column << "':" << reference(y_column)
                 << " with lines dt 2 title '" << vehicle_ids[i] << " reference'";
        }
      }
      script << "\n";
    };
    int object = 1;
    script << "set title 'top view'\nset xlabel 'x east (m)'\nset ylabel 'y north (m)'\nset size ratio -1\n";
    for (const BridgeElement& element : scenario.world.bridge) writeOutline(script, element, 0, 1, object++);
    plotLines("x", "y", false);
    script << "unset object\nset title 'side view'\nset xlabel 'x east (m)'\nset ylabel 'z up (m)'\n";
    for (const BridgeElement& element : scenario.world.bridge) writeOutline(script, element, 0, 2, object++);
    plotLines("x", "z", false);
    script << "unset object\nset size noratio\nset title 'altitude'\nset xlabel 't (s)'\nset ylabel 'z (m)'\n";
    script << "plot ";
    for (std::size_t i = 0; i < vehicle_ids.size(); ++i) {
      const std::string file = "'telemetry_" + vehicle_ids[i] + ".csv'";
      script << (i ? ", " : "") << file << " using 't':'z' with lines lw 2 title '" << vehicle_ids[i] << "', " << file
             << " using 't':" << reference("z") << " with lines dt 2 title '" << vehicle_ids[i] << " reference'";
    }
    script << "\nset title 'tracking error'\nset ylabel 'distance to reference (m)'\nplot ";
    for (std::size_t i = 0; i < vehicle_ids.size(); ++i) {
      const std::string file = "'telemetry_" + vehicle_ids[i] + ".csv'";
      script << (i ? ", " : "") << file
             << " using 't':(column('tracking') > 0 ? sqrt((column('x')-column('ref_x'))**2+"
                "(column('y')-column('ref_y'))**2+(column('z')-column('ref_z'))**2) : NaN) with lines title '"
             << vehicle_ids[i] << "'";
    }
    script << "\nunset multiplot\n";
  }
  drawScript(directory, "trajectory.gp", "trajectory.png", written);
  return written;
}

std::vector<std::string> writeForcePlot(const std::string& directory, const std::string& title,
                                        const std::string& vehicle_id, std::optional<double> contact_time_s) {
  std::vector<std::string> written;
  const std::string script_name = "force_" + vehicle_id + ".gp";
  const std::string image_name = "force_" + vehicle_id + ".png";
  {
    std::ofstream script(directory + "/" + script_name);
    const std::string file = "'telemetry_" + vehicle_id + ".csv'";
    writeScriptPreamble(script, script_name, image_name, 1400, 1000);
    script << "set multiplot layout 3,1 title '" << title << ": contact force of " << vehicle_id
           << " (world frame; dashed: reference, thin: true pressing force, thick: filtered measurement)'\n";
    if (contact_time_s) {
      script << "set arrow from " << *contact_time_s << ", graph 0 to " << *contact_time_s
             << ", graph 1 nohead dt 3 lc rgb '#aa0000'\n";
      script << "set label 'contact' at " << *contact_time_s << ", graph 0.92 offset 0.5,0 tc rgb '#aa0000'\n";
    }
    script << "set xlabel 't (s)'\nset key top left\n";
    for (const char* axis : {"x", "y", "z"}) {
      script << "set ylabel 'f_" << axis << " (N)'\nplot " << file << " using 't':'f_true_" << axis
             << "' with lines lw 1 lc rgb '#999999' title 'true', " << file << " using 't':'f_meas_" << axis
             << "' with lines lw 2 lc rgb '#0060ad' title 'measured (filtered)', " << file << " using 't':'f_ref_" << axis
             << "' with lines dt 2 lw 2 lc rgb '#dd181f' title 'reference'\n";
    }
    script << "unset multiplot\n";
  }
  drawScript(directory, script_name, image_name, written);
  return written;
}

std::vector<std::string> writeSweepForcePlot(const std::string& directory, const std::string& title,
                                             const std::vector<std::string>& series) {
  std::vector<std::string> written;
  if (series.size() < 3) return written;
  {
    std::ofstream script(directory + "/sweep_force.gp");
    writeScriptPreamble(script, "sweep_force.gp", "sweep_force.png", 1400, 700);
    script << "set title '" << title
           << ": measured contact force after contact'\nset xlabel 't - t_contact (s)'\n"
              "set ylabel '|f| (N)'\nset xrange [-1:15]\nset key bottom right\nplot ";
    for (std::size_t i = 0; i + 2 < series.size(); i += 3) {
      script << (i ? ", " : "") << "'" << series[i] << "' using (column('t') - " << series[i + 1]
             << "):(sqrt(column('f_meas_x')**2 + column('f_meas_y')**2 + column('f_meas_z')**2)) with lines lw 2 title '"
             << series[i + 2] << "'";
    }
    script << ", '" << series[0] << "' using (column('t') - " << series[1]
           << "):(sqrt(column('f_ref_x')**2 + column('f_ref_y')**2 + column('f_ref_z')**2)) with lines dt 2 lc rgb '#000000' title 'reference'\n";
  }
  drawScript(directory, "sweep_force.gp", "sweep_force.png", written);
  return written;
}

std::vector<std::string> writeSweepStiffnessPlot(const std::string& directory, const std::string& title,
                                                 const std::vector<StiffnessPoint>& points) {
  std::vector<std::string> written;
  if (points.empty()) return written;
  double highest = 0.0, lowest = std::numeric_limits<double>::infinity();
  for (const StiffnessPoint& point : points) {
    highest = std::max({highest, point.true_n_per_m, point.estimate_n_per_m});
    lowest = std::min({lowest, point.true_n_per_m, point.lower_n_per_m});
  }
  const double top = 10.0 * highest;  // an open interval is drawn to the top of the plot
  {
    std::ofstream data(directory + "/sweep_stiffness.csv");
    data << "true_n_per_m,effective_n_per_m,estimate_n_per_m,lower_n_per_m,upper_n_per_m,resolved\n";
    for (const StiffnessPoint& point : points) {
      data << point.true_n_per_m << ',' << point.effective_n_per_m << ',' << point.estimate_n_per_m << ','
           << point.lower_n_per_m << ',' << (std::isfinite(point.upper_n_per_m) ? point.upper_n_per_m : top) << ','
           << (point.resolved ? 1 : 0) << '\n';
    }
  }
  written.push_back("sweep_stiffness.csv");
  {
    std::ofstream script(directory + "/sweep_stiffness.gp");
    writeScriptPreamble(script, "sweep_stiffness.gp", "sweep_stiffness.png", 900, 700);
    script << "set title '" << title
           << ": surface stiffness the agent measured'\nset logscale xy\nset xlabel 'wall stiffness (N/m)'\n"
              "set ylabel 'stiffness (N/m)'\nset xrange [*:*]\nset yrange ["
           << 0.5 * lowest << ":" << top << "]\nset key top left\nset offsets graph 0.05, graph 0.05, 0, 0\n";
    script << "plot x with lines dt 2 lc rgb '#000000' title 'measured = true', "
              "'sweep_stiffness.csv' using 1:(column('resolved') == 1 ? column(3) : NaN):4:5 "
              "with yerrorbars pt 7 ps 1.5 title 'agent: estimate, 2-sigma interval', "
              "'' using 1:(column('resolved') == 0 ? column(4) : NaN):4:5 "
              "with yerrorbars pt 9 ps 1.5 title 'agent: lower bound only (depth below odometry resolution)', "
              "'' using 1:2 with points pt 2 ps 2 lw 2 title 'what the simulated contact did'\n";
  }
  drawScript(directory, "sweep_stiffness.gp", "sweep_stiffness.png", written);
  return written;
}

std::vector<std::string> writeCurePlot(const std::string& directory, const std::string& mission_id,
                                       const std::string& vehicle_id, double cure_start_s, double force_n) {
  std::vector<std::string> written;
  const std::string script_name = "cure_" + mission_id + ".gp";
  const std::string image_name = "cure_" + mission_id + ".png";
  {
    std::ofstream script(directory + "/" + script_name);
    writeScriptPreamble(script, script_name, image_name, 1400, 700);
    script << "set title '" << mission_id << ": pressing force during the cure ("
           << vehicle_id << ")'\nset xlabel 't since the cure began (s)'\nset ylabel 'force (N)'\nset key outside bottom\n";
    script << "set xrange [-5:*]\nplot 'telemetry_" << vehicle_id << ".csv' using (column('t')-" << cure_start_s
           << "):(sqrt(column('f_true_x')**2 + column('f_true_y')**2 + column('f_true_z')**2)) with lines title "
              "'true pressing force |f|', '' using (column('t')-" << cure_start_s
           << "):(sqrt(column('f_meas_x')**2 + column('f_meas_y')**2 + column('f_meas_z')**2)) with lines title "
              "'agent filtered |f|', " << force_n << " with lines dt 2 lw 2 title 'reference'\n";
  }
  drawScript(directory, script_name, image_name, written);
  return written;
}

}  // namespace bondline::runner
