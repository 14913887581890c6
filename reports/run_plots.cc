#include "reports/run_plots.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "engine/output_file.h"
#include "engine/resources.h"
#include "reference/input_error.h"
#include "reports/figures_script.h"

namespace coscad {

void write_run_plots(const std::string& dir, const std::string& csv_text, const nlohmann::json& run) {
  nlohmann::json flights = nlohmann::json::array();
  if (run.contains("flights")) {
    for (const nlohmann::json& f : run["flights"]) {
      if (f.value("landed", false)) {
        flights.push_back({f["lift_off"]["drive_angle_deg"], f["recontact"]["drive_angle_deg"]});
      }
    }
  }
  const std::string label = run["case"]["program"]["motion"].get<std::string>() + ", " +
                            format_number(run["case"]["speed_rpm"].get<double>()) + " rpm";
  nlohmann::json index = nlohmann::json::array();
  const char* kinds[][2] = {{"acceleration", "Follower and theoretical acceleration"},
                            {"contact_force", "Contact force and pressure angle"},
                            {"torque_speed", "Cam torque and speed"},
                            {"lift_error", "Lift error"}};
  for (const auto& [kind, title] : kinds) {
    index.push_back({{"name", kind}, {"title", std::string(title) + " (" + label + ")"}, {"kind", kind},
                     {"csv", "traces/run.csv"}, {"flights", flights}, {"svg", true},
                     {"cycle", run["solver"]["reported_cycle"]}});
  }
  std::error_code ec;
  std::filesystem::create_directories(dir + "/traces", ec);
  if (ec) throw_input_error("--plot/--out " + dir, "a folder that can be created", ec.message());
  write_output(dir + "/traces/run.csv", csv_text);
  write_output(dir + "/traces/index.json", index.dump(2) + "\n");
  if (const auto failure = run_make_figures(report_script(data_dir()), dir)) {
    throw std::runtime_error("plot: reports/make_figures.py failed: " + *failure);
  }
  // One page that shows them all (DIR/report.html).
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>coscad run: " + label +
                     "</title></head>\n<body>\n<h1>coscad simulate: " + label + "</h1>\n";
  for (const auto& [kind, title] : kinds) {
    html += std::string("<h2>") + title + "</h2>\n<p><img src=\"figures/" + kind + ".png\" alt=\"" + title +
            "\" width=\"900\" height=\"500\"> <a href=\"figures/" + kind + ".svg\">SVG</a></p>\n";
  }
  write_output(dir + "/report.html", html + "</body></html>\n");
}

}  // namespace coscad
