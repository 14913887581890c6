#include "cli/report_figures.h"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/trace_csv.h"
#include "reference/input_error.h"
#include "reports/figure_files.h"
#include "validation/toml_strings.h"

namespace coscad::cli {
namespace {

Case case_from(const std::vector<std::string>& settings) {
  Case c;
  for (const std::string& s : settings) apply_assignment(c, s);
  return c;
}

// Runs the case: its trace, and the index entry's kind and reported cycle.
FigureFile cam_angle_figure(const FigureRequest& f, bool small) {
  const SimulationResult r = simulate_case(case_from(f.settings));
  return {{f.name, f.title, "figures/" + f.name + ".png", small}, {{"kind", f.kind}, {"cycle", r.resolved.cycles}},
          trace_csv(r)};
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
  std::vector<FigureFile> figures;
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
        figures.push_back({{name, title, "figures/" + name + ".png"},
                           {{"kind", kind}, {"x_label", f["x_label"].value_or(std::string())}, {"x", xs},
                            {"series", series}},
                           ""});
      } else {
        figures.push_back(cam_angle_figure({name, title, kind, settings}, false));
      }
    }
  }
  for (const FigureRequest& f : extra) figures.push_back(cam_angle_figure(f, true));
  return write_figure_files(report_script(data_dir), report_dir, figures, problem);
}

}  // namespace coscad::cli
