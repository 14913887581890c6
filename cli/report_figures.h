// The data behind the report's figures (data/report/figures.toml): runs the
// cases through the engine; reports/figure_files.h writes DIR/traces/NAME.csv
// and DIR/traces/index.json and has reports/make_figures.py draw
// DIR/figures/NAME.png. The report itself only reads these files.
#pragma once

#include <string>
#include <vector>

#include "reports/report.h"

namespace coscad::cli {

// A cam-angle figure beyond those of figures.toml (the joint suite's best
// realisations): drawn small.
struct FigureRequest {
  std::string name, title, kind;
  std::vector<std::string> settings;
};

// The figures drawn; if drawing failed (no python3 or matplotlib), an empty
// list and the reason in `problem`.
std::vector<ReportFigure> make_report_figures(const std::string& data_dir, const std::string& report_dir,
                                              std::string& problem, const std::vector<FigureRequest>& extra = {});

}  // namespace coscad::cli
