#include "reports/figure_files.h"

#include <filesystem>

#include "engine/output_file.h"
#include "reports/figures_script.h"

namespace coscad {

std::vector<ReportFigure> write_figure_files(const std::string& script, const std::string& dir,
                                             const std::vector<FigureFile>& figures, std::string& problem) {
  std::filesystem::create_directories(dir + "/traces");
  nlohmann::json index = nlohmann::json::array();
  std::vector<ReportFigure> drawn;
  for (const FigureFile& f : figures) {
    nlohmann::json entry = f.entry;
    entry["name"] = f.figure.name;
    entry["title"] = f.figure.title;
    if (!f.trace_csv.empty()) {
      const std::string csv = "traces/" + f.figure.name + ".csv";
      write_output(dir + "/" + csv, f.trace_csv);
      entry["csv"] = csv;
    }
    if (f.figure.small) entry["size"] = "small";
    index.push_back(entry);
    drawn.push_back(f.figure);
  }
  write_output(dir + "/traces/index.json", index.dump(2) + "\n");
  if (const auto failure = run_make_figures(script, dir)) {
    problem = "figures not drawn: reports/make_figures.py failed: " + *failure;
    return {};
  }
  return drawn;
}

}  // namespace coscad
