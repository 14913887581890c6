// The validation report: every table, thesis value beside the reproduced
// one with relative deviation, tolerance and verdict, as a self-contained
// HTML page and a Markdown twin. Reads results only; never calls the model.
#pragma once

#include <string>
#include <vector>

#include "validation/joint_suite.h"
#include "validation/table_suite.h"

namespace coscad {

struct ReportFigure {
  std::string name;
  std::string title;
  std::string file;  // relative to the report folder
  bool small = false;  // drawn small (the joint suite's best realisations)
};

// A table shown at the top of the report, before the per-table sections
// (compare's per-case summary and its accuracy-and-cost table).
struct ReportTable {
  std::string title;
  std::string note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportMetadata {
  std::string version;
  double wall_time_s;  // < 0: not shown
  std::string title = "coscad validation report";
  std::string git_commit;   // of the source tree, or "unknown"
  std::string run_notes;    // solver settings, seeds
  std::vector<ReportFigure> figures;
  std::string figures_problem;  // why there are none, if drawing failed
  std::vector<ReportTable> intro_tables;
};

// Writes DIR/report.html and DIR/report.md (creating DIR); each file is
// written whole or not at all.
// `joint`: the joint suite's families, each with the thesis beside its
// best-matching realisation.
void write_report(const std::string& dir, const std::vector<TableResult>& tables,
                  const ReportMetadata& meta, const std::vector<JointFamilyResult>& joint = {});

}  // namespace coscad
