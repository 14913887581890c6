#include "cli/report_figures.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/output_file.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/trace_csv.h"
#include "reference/input_error.h"
#include "validation/toml_strings.h"

namespace coscad::cli {
namespace {



Case case_from(const std::vector<std::string>& settings) {
  Case c;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

// Runs the case and writes its trace; the index entry for make_figures.py.
nlohmann::json cam_angle_figure(const std::string& report_dir, const FigureRequest& f) {
  const SimulationResult r = simulate_case(case_from(f.settings));
  write_output(report_dir + "/traces/" + f.name + ".csv", trace_csv(r));
  return {{"name", f.name}, {"title", f.title}, {"kind", f.kind}, {"csv", "traces/" + f.name + ".csv"},
          {"cycle", r.resolved.cycles}};
}

}  // namespace

std::vector<ReportFigure> make_report_figures(const std::string& data_dir, const std::string& report_dir,
                                              std::string& problem, const std::vector<FigureRequest>& extra) {
  const std::string spec = data_dir + "/report/figures.toml";
  toml::table t;
  try {
    t = toml::parse_file(spec);
  } catch (const toml::parse_error& e) {
    throw InputError(spec + ":" + std::to_string(e.source().begin.line) + ": expected valid TOML, got " +
                     std::string(e.description()));
  }
  std::filesystem::create_directories(report_dir + "/traces");
  nlohmann::json index = nlohmann::json::array();
  std::vector<ReportFigure> figures;
  if (const toml::array* list = t["figure"].as_array()) {
    for (const toml::node& n : *list) {
      const toml::table& f = *n.as_table();
      const std::string name = f["name"].value_or(std::string());
      const std::string title = f["title"].value_or(std::string());
      const std::string kind = f["kind"].value_or(std::string());
      const std::vector<std::string> settings = toml_strings(f["set"]);
      if (kind == "sweep") {
        const std::string x_key = f["x_key"].value_or(std::string());
        nlohmann::json xs = nlohmann::json::array(), series = nlohmann::json::array();
        std::vector<nlohmann::json> results;
        if (const toml::array* xa = f["x"].as_array()) {
          for (const toml::node& x : *xa) {
            const double v = x.value<double>().value_or(0.0);
            xs.push_back(v);
            std::vector<std::string> s = settings;
            s.push_back(x_key + "=" + format_number(v));
            results.push_back(simulation_to_json(simulate_case(case_from(s)), false));
          }
        }
        if (const toml::array* sa = f["series"].as_array()) {
          for (const toml::node& sn : *sa) {
            const toml::table& st = *sn.as_table();
            nlohmann::json ys = nlohmann::json::array();
            const std::string quantity = st["quantity"].value_or(std::string());
            for (const nlohmann::json& r : results) {
              const nlohmann::json* y = json_at(r, quantity);
              ys.push_back(y && y->is_number() ? y->get<double>() : 0.0);
            }
            series.push_back({{"label", st["label"].value_or(std::string())},
                              {"y", ys},
                              {"axis", st["axis"].value_or(std::string("left"))}});
          }
        }
        index.push_back({{"name", name}, {"title", title}, {"kind", kind},
                         {"x_label", f["x_label"].value_or(std::string())}, {"x", xs}, {"series", series}});
      } else {
        index.push_back(cam_angle_figure(report_dir, {name, title, kind, settings}));
      }
      figures.push_back({name, title, "figures/" + name + ".png"});
    }
  }
  for (const FigureRequest& f : extra) {
    nlohmann::json entry = cam_angle_figure(report_dir, f);
    entry["size"] = "small";
    index.push_back(entry);
    figures.push_back({f.name, f.title, "figures/" + f.name + ".png", true});
  }
  write_output(report_dir + "/traces/index.json", index.dump(2) + "\n");
  const std::string log = report_dir + "/traces/make_figures.log";
  const std::string command = "python3 '" + report_script(data_dir) + "' '" +
                              report_dir + "' > '" + log + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    problem = "figures not drawn: reports/make_figures.py failed: " + text.str();
    return {};
  }
  return figures;
}

}  // namespace coscad::cli
