#include "reports/run_plots.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/output_file.h"
#include "engine/resources.h"
#include "reference/input_error.h"
#include "reports/figures_script.h"

namespace coscad {
namespace {

// A figure of the run: its kind in reports/make_figures.py, its title, and
// the trace columns the script reads for it (KIND_COLUMNS there, besides
// cam_angle_deg and segment).
struct RunFigure {
  const char* kind;
  const char* title;
  std::vector<const char*> columns;
};

const std::vector<RunFigure>& run_figures() {
  static const std::vector<RunFigure> figures = {
      {"svaj",
       "Lift, velocity, acceleration and jerk of the program",
       {"theoretical_lift_m", "theoretical_velocity_m_per_s", "theoretical_accel_m_per_s2",
        "theoretical_jerk_m_per_s3"}},
      {"acceleration", "Follower and theoretical acceleration",
       {"theoretical_accel_m_per_s2", "follower_accel_m_per_s2"}},
      {"contact_force", "Contact force and pressure angle", {"contact_force_N", "pressure_angle_deg"}},
      {"contact_stress", "Contact stress", {"contact_stress_Pa"}},
      {"spring_margin", "Spring force, required force and margin",
       {"spring_force_N", "spring_required_force_N", "spring_margin"}},
      {"torque_speed", "Cam torque and speed", {"cam_torque_N_m", "cam_speed_rad_per_s"}},
      {"lift_error", "Lift error", {"lift_error_m"}},
  };
  return figures;
}

// Checked reading of the run's JSON: a missing or mistyped member stops
// with one line naming the file and the key.
class RunJson {
 public:
  explicit RunJson(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& expected, const nlohmann::json* got) const {
    std::string received = "nothing (missing)";
    if (got != nullptr) {
      received = got->dump();
      if (received.size() > 60) received = received.substr(0, 57) + "...";
    }
    throw_input_error(source_ + ": " + key, expected, received);
  }
  const nlohmann::json* find(const nlohmann::json& j, const std::string& member) const {
    if (!j.is_object()) return nullptr;
    const auto it = j.find(member);
    return it == j.end() ? nullptr : &*it;
  }
  const nlohmann::json& object(const nlohmann::json& j, const std::string& member, const std::string& key) const {
    const nlohmann::json* v = find(j, member);
    if (v == nullptr || !v->is_object()) fail(key, "an object", v);
    return *v;
  }
  std::string text(const nlohmann::json& j, const std::string& member, const std::string& key) const {
    const nlohmann::json* v = find(j, member);
    if (v == nullptr || !v->is_string()) fail(key, "a string", v);
    return v->get<std::string>();
  }
  double number(const nlohmann::json& j, const std::string& member, const std::string& key,
                const std::string& expected = "a number") const {
    const nlohmann::json* v = find(j, member);
    if (v == nullptr || !v->is_number()) fail(key, expected, v);
    return v->get<double>();
  }
  // A cam angle in [0, 360] deg.
  double angle(const nlohmann::json& v, const std::string& key) const {
    if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 360.0) {
      fail(key, "a cam angle in 0..360 deg", &v);
    }
    return v.get<double>();
  }

 private:
  std::string source_;
};

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// The program as the titles name it, and the segments to shade. For a
// whole-cam table case.program.segment is the segments used only when the
// JSON says where they came from (program.segments_source, given or found);
// a JSON without it may list the case's unused default segments, so the
// trace's segment column is shaded instead (segments empty).
struct ProgramView {
  std::string label;
  nlohmann::json segments = nlohmann::json::array();
};

ProgramView program_view(const RunJson& in, const nlohmann::json& program) {
  const std::string motion = in.text(program, "motion", "case.program.motion");
  const bool table = motion == "table";
  const std::string table_label =
      table ? "table " + base_name(in.text(program, "table_file", "case.program.table_file")) : "";
  if (table && in.find(program, "segments_source") == nullptr) return {table_label, {}};
  struct Piece {
    double start_deg, end_deg;
    std::string kind, law;
  };
  std::vector<Piece> pieces;
  std::vector<std::string> laws;  // of the rises and returns, in order of appearance
  if (const nlohmann::json* list = in.find(program, "segment")) {
    if (!list->is_array()) in.fail("case.program.segment", "a list of segments", list);
    double start = 0.0;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const nlohmann::json& s = (*list)[i];
      const std::string key = "case.program.segment[" + std::to_string(i) + "]";
      const std::string kind = in.text(s, "kind", key + ".kind");
      const double end = in.number(s, "end_deg", key + ".end_deg", "a cam angle in 0..360 deg");
      if (!(end > start && end <= 360.0)) {
        in.fail(key + ".end_deg", "a cam angle above the segment's start " + format_number(start) + " deg, at most 360",
                in.find(s, "end_deg"));
      }
      std::string law;
      if (kind != "dwell" && !table) {
        law = in.find(s, "motion") ? in.text(s, "motion", key + ".motion") : motion;
        if (law == "table") law = "table " + base_name(in.text(s, "table_file", key + ".table_file"));
        if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
      }
      pieces.push_back({start, end, kind, law});
      start = end;
    }
  }
  ProgramView view;
  if (table) {
    laws.clear();  // every segment reads the one table
    view.label = table_label;
  } else if (laws.size() <= 1) {
    view.label = laws.empty() ? motion : laws.front();
  } else {
    view.label = "mixed: ";
    for (std::size_t k = 0; k < laws.size(); ++k) view.label += (k ? ", " : "") + laws[k];
  }
  for (const Piece& p : pieces) {
    // In a mixed program each stroke's shading names its law.
    const std::string label = laws.size() > 1 && !p.law.empty() ? p.kind + " (" + p.law + ")" : p.kind;
    view.segments.push_back({{"start_deg", p.start_deg}, {"end_deg", p.end_deg}, {"kind", p.kind}, {"label", label}});
  }
  return view;
}

// The column names of the trace's header line.
std::vector<std::string> csv_columns(const std::string& csv_text) {
  std::string header = csv_text.substr(0, csv_text.find('\n'));
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::vector<std::string> columns;
  std::size_t from = 0;
  while (from <= header.size()) {
    const std::size_t comma = std::min(header.find(',', from), header.size());
    columns.push_back(header.substr(from, comma - from));
    from = comma + 1;
  }
  return columns;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

void write_run_plots(const std::string& dir, const std::string& csv_text, const nlohmann::json& run,
                     const std::string& source) {
  // Everything is read and checked before anything is written.
  const RunJson in(source);
  const nlohmann::json& c = in.object(run, "case", "case");
  const ProgramView program = program_view(in, in.object(c, "program", "case.program"));
  const double rpm = in.number(c, "speed_rpm", "case.speed_rpm", "a cam speed in rpm");
  const nlohmann::json& solver = in.object(run, "solver", "solver");
  const nlohmann::json* cycle = in.find(solver, "reported_cycle");
  if (cycle == nullptr || !cycle->is_number_integer()) in.fail("solver.reported_cycle", "an integer", cycle);

  nlohmann::json flights = nlohmann::json::array();
  if (const nlohmann::json* list = in.find(run, "flights")) {
    if (!list->is_array()) in.fail("flights", "a list of flights", list);
    for (std::size_t i = 0; i < list->size(); ++i) {
      const nlohmann::json& f = (*list)[i];
      const std::string key = "flights[" + std::to_string(i) + "]";
      const nlohmann::json* landed = in.find(f, "landed");
      if (landed != nullptr && !landed->is_boolean()) in.fail(key + ".landed", "true or false", landed);
      if (landed == nullptr || !landed->get<bool>()) continue;  // no re-contact: no band to draw
      const auto drive_angle = [&](const char* end) {
        const std::string at = key + "." + end;
        const nlohmann::json* a = in.find(in.object(f, end, at), "drive_angle_deg");
        if (a == nullptr) in.fail(at + ".drive_angle_deg", "a cam angle in 0..360 deg", a);
        return in.angle(*a, at + ".drive_angle_deg");
      };
      flights.push_back({drive_angle("lift_off"), drive_angle("recontact")});
    }
  }
  // The acceleration breaks the lift tables' fits found.
  std::vector<double> breaks;
  if (const nlohmann::json* tables = in.find(run, "lift_tables")) {
    if (!tables->is_array()) in.fail("lift_tables", "a list of lift tables", tables);
    for (std::size_t i = 0; i < tables->size(); ++i) {
      const std::string key = "lift_tables[" + std::to_string(i) + "].breaks_deg";
      const nlohmann::json* b = in.find((*tables)[i], "breaks_deg");
      if (b == nullptr) continue;
      if (!b->is_array()) in.fail(key, "a list of cam angles in 0..360 deg", b);
      for (std::size_t k = 0; k < b->size(); ++k) breaks.push_back(in.angle((*b)[k], key + "[" + std::to_string(k) + "]"));
    }
  }
  std::sort(breaks.begin(), breaks.end());
  std::string lift_error_mode;
  if (const nlohmann::json* le = in.find(run, "lift_error")) {
    if (in.find(*le, "mode") != nullptr) lift_error_mode = in.text(*le, "mode", "lift_error.mode");
  }

  const std::vector<std::string> columns = csv_columns(csv_text);
  for (const char* col : {"cam_angle_deg", "segment"}) {  // every figure's x axis and shading
    if (std::find(columns.begin(), columns.end(), col) == columns.end()) {
      std::string header = csv_text.substr(0, std::min(csv_text.find('\n'), std::size_t{60}));
      throw_input_error(source + ": trace_csv", std::string("a coscad simulate trace, its header naming ") + col,
                        "the header '" + header + "'");
    }
  }
  const std::string label = program.label + ", " + format_number(rpm) + " rpm";
  nlohmann::json index = nlohmann::json::array();
  std::vector<std::string> notes;  // per figure: empty when drawn, else why not
  for (const RunFigure& f : run_figures()) {
    const std::string kind = f.kind;
    std::string missing;
    for (const char* col : f.columns) {
      if (std::find(columns.begin(), columns.end(), col) == columns.end()) missing += (missing.empty() ? "" : ", ") + std::string(col);
    }
    if (!missing.empty()) {
      notes.push_back("Not drawn: the trace has no column " + missing +
                      " (a trace written by an older coscad; run coscad simulate again to draw it).");
      continue;
    }
    if (kind == "lift_error" && lift_error_mode == "none") {
      notes.push_back("Not drawn: this run has no lift error (lift_error.mode = none).");
      continue;
    }
    notes.emplace_back();
    nlohmann::json entry = {{"name", kind}, {"title", std::string(f.title) + " (" + label + ")"}, {"kind", kind},
                            {"csv", "traces/run.csv"}, {"svg", true}};
    if (!program.segments.empty()) entry["segments"] = program.segments;
    if (kind == "svaj" || kind == "acceleration") entry["breaks"] = breaks;
    if (kind != "svaj") {  // the program's curves: no cycle, no flights
      entry["flights"] = flights;
      entry["cycle"] = *cycle;
    }
    index.push_back(entry);
  }

  std::error_code ec;
  std::filesystem::create_directories(dir + "/traces", ec);
  if (ec) throw_input_error("--plot/--out " + dir, "a folder that can be created", ec.message());
  write_output(dir + "/traces/run.csv", csv_text);
  write_output(dir + "/traces/index.json", index.dump(2) + "\n");
  if (const auto failure = run_make_figures(report_script(data_dir()), dir)) {
    throw std::runtime_error("plot: reports/make_figures.py failed: " + *failure);
  }
  // One page that shows them all (DIR/report.html), a note where a figure is not drawn.
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>coscad run: " +
                     html_escape(label) + "</title></head>\n<body>\n<h1>coscad simulate: " + html_escape(label) +
                     "</h1>\n";
  for (std::size_t i = 0; i < run_figures().size(); ++i) {
    const RunFigure& f = run_figures()[i];
    const std::string kind = f.kind;
    html += std::string("<h2>") + f.title + "</h2>\n";
    if (!notes[i].empty()) {
      html += "<p class=\"note\" id=\"note-" + kind + "\">" + html_escape(notes[i]) + "</p>\n";
      continue;
    }
    const char* height = kind == "svaj" ? "900" : kind == "spring_margin" ? "700" : "500";
    html += "<p><img src=\"figures/" + kind + ".png\" alt=\"" + f.title + "\" width=\"900\" height=\"" + height +
            "\"> <a href=\"figures/" + kind + ".svg\">SVG</a></p>\n";
  }
  write_output(dir + "/report.html", html + "</body></html>\n");
}

}  // namespace coscad
