// The files behind the validation report's figures: DIR/traces/NAME.csv
// (the trace a cam-angle figure draws), DIR/traces/index.json (the figure
// list of reports/make_figures.py), and the figures the script draws,
// DIR/figures/NAME.png. Reads results; never calls the model (the runs are
// made by cli/report_figures.cc).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/report.h"

namespace coscad {

// One figure: what the report shows (its file is figures/NAME.png), its
// entry of index.json (kind and data: the reported cycle, or a sweep's x
// and series; name, title, csv and size are set from `figure` and `trace`),
// and the trace CSV text of a cam-angle figure (empty for a sweep).
struct FigureFile {
  ReportFigure figure;
  nlohmann::json entry;
  std::string trace_csv;
};

// Writes the traces and index.json (creating DIR/traces) and runs
// make_figures.py (`script`). The figures drawn; if drawing failed (no
// python3 or matplotlib), an empty list and the reason in `problem`.
std::vector<ReportFigure> write_figure_files(const std::string& script, const std::string& dir,
                                             const std::vector<FigureFile>& figures, std::string& problem);

}  // namespace coscad
