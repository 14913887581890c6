#include "reports/report.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/output_file.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string percent(const CheckResult& c) {
  if (!c.relative_deviation) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100.0 * *c.relative_deviation);
  return buf;
}

struct Totals {
  std::size_t passed = 0, failed = 0, explained = 0;
};

Totals totals(const std::vector<TableResult>& tables) {
  Totals t;
  for (const TableResult& r : tables) {
    for (const CheckResult& c : r.checks) (c.passed ? t.passed : c.explained ? t.explained : t.failed) += 1;
  }
  return t;
}

std::string markdown(const std::vector<TableResult>& tables, const ReportMetadata& m) {
  const Totals t = totals(tables);
  std::ostringstream o;
  o << "# " << m.title << "\n\n"
    << "coscad " << m.version << (m.wall_time_s >= 0 ? "; wall time " + format_number(m.wall_time_s) + " s" : "")
    << "; solver RK4, 0.1 deg step, third cycle reported (thesis section 5.2), unless a check says otherwise.\n\n"
    << "Source commit " << m.git_commit << ". " << m.run_notes << "\n\n"
    << "**" << t.passed << " passed, " << t.failed << " failed, " << t.explained << " explained**\n\n";
  for (const ReportTable& it : m.intro_tables) {
    o << "## " << it.title << "\n\n" << (it.note.empty() ? "" : it.note + "\n\n") << "|";
    for (const std::string& h : it.header) o << " " << h << " |";
    o << "\n|";
    for (std::size_t i = 0; i < it.header.size(); ++i) o << "---|";
    o << "\n";
    for (const auto& row : it.rows) {
      o << "|";
      for (const std::string& cell : row) o << " " << cell << " |";
      o << "\n";
    }
    o << "\n";
  }
  if (!m.figures.empty() || !m.figures_problem.empty()) {
    o << "## Figures\n\n";
    if (!m.figures_problem.empty()) o << "*" << m.figures_problem << "*\n\n";
    for (const ReportFigure& f : m.figures) o << "![" << f.title << "](" << f.file << ")\n\n" << f.title << "\n\n";
  }
  for (const TableResult& r : tables) {
    o << "## " << r.id << " " << r.title << "\n\n"
      << "Spec: `data/validation/" << r.spec_file << "`\n\n"
      << "| check | quantity | thesis | coscad | deviation | tolerance | reason | verdict |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (const CheckResult& c : r.checks) {
      o << "| " << c.id << " | `" << c.quantity << "` | " << c.reference << " | " << c.computed << " | "
        << percent(c) << " | " << describe_tolerance(c.tolerance) << " | " << c.tolerance.reason << " | "
        << (c.passed ? "pass" : c.explained ? "explained: " + c.explanation : "**FAIL**") << " |\n";
    }
    o << "\n";
  }
  return o.str();
}

std::string html(const std::vector<TableResult>& tables, const ReportMetadata& m) {
  const Totals t = totals(tables);
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>" << html_escape(m.title) << "</title><style>"
    << "body{font-family:sans-serif;margin:2em;max-width:90em}"
    << "table{border-collapse:collapse;margin-bottom:2em;font-size:90%}"
    << "td,th{border:1px solid #bbb;padding:3px 6px}th{background:#eee}"
    << "td.num{text-align:right}.fail{background:#fdd}.pass{background:#dfd}.explained{background:#ffd}"
    << "</style></head><body>\n<h1>" << html_escape(m.title) << "</h1>\n"
    << "<p>coscad " << html_escape(m.version)
    << (m.wall_time_s >= 0 ? "; wall time " + format_number(m.wall_time_s) + " s" : "")
    << "; solver RK4, 0.1 deg step, third cycle reported (thesis section 5.2), unless a check says otherwise.</p>\n"
    << "<p>Source commit " << html_escape(m.git_commit) << ". " << html_escape(m.run_notes) << "</p>\n"
    << "<p><strong>" << t.passed << " passed, " << t.failed << " failed, " << t.explained
    << " explained</strong></p>\n";
  for (const ReportTable& it : m.intro_tables) {
    o << "<h2>" << html_escape(it.title) << "</h2>\n";
    if (!it.note.empty()) o << "<p>" << html_escape(it.note) << "</p>\n";
    o << "<table><tr>";
    for (const std::string& h : it.header) o << "<th>" << html_escape(h) << "</th>";
    o << "</tr>\n";
    for (const auto& row : it.rows) {
      o << "<tr>";
      for (const std::string& cell : row) o << "<td>" << html_escape(cell) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  o << "<ul>";
  for (const TableResult& r : tables) {
    o << "<li><a href=\"#" << html_escape(r.id) << "\">" << html_escape(r.id + " " + r.title) << "</a></li>";
  }
  if (!m.figures.empty() || !m.figures_problem.empty()) o << "<li><a href=\"#figures\">Figures</a></li>";
  o << "</ul>\n";
  if (!m.figures.empty() || !m.figures_problem.empty()) {
    o << "<h2 id=\"figures\">Figures</h2>\n";
    if (!m.figures_problem.empty()) o << "<p><em>" << html_escape(m.figures_problem) << "</em></p>\n";
    for (const ReportFigure& f : m.figures) {
      o << "<figure><img src=\"" << html_escape(f.file) << "\" alt=\"" << html_escape(f.title)
        << "\" width=\"900\"><figcaption>" << html_escape(f.title) << "</figcaption></figure>\n";
    }
  }
  for (const TableResult& r : tables) {
    o << "<h2 id=\"" << html_escape(r.id) << "\">" << html_escape(r.id + " " + r.title) << "</h2>\n"
      << "<p>Spec: <code>data/validation/" << html_escape(r.spec_file) << "</code></p>\n"
      << "<table><tr><th>check</th><th>quantity</th><th>provenance</th><th>thesis</th><th>coscad</th>"
      << "<th>deviation</th><th>tolerance</th><th>reason</th><th>verdict</th></tr>\n";
    for (const CheckResult& c : r.checks) {
      o << "<tr class=\"" << verdict(c) << "\"><td>" << html_escape(c.id) << "</td><td><code>"
        << html_escape(c.quantity) << "</code></td><td>" << html_escape(c.provenance) << "</td><td class=\"num\">"
        << html_escape(c.reference) << "</td><td class=\"num\">" << html_escape(c.computed)
        << "</td><td class=\"num\">" << percent(c) << "</td><td>" << html_escape(describe_tolerance(c.tolerance))
        << "</td><td>" << html_escape(c.tolerance.reason) << "</td><td>"
        << html_escape(c.explained ? "explained: " + c.explanation : verdict(c))
        << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace

void write_report(const std::string& dir, const std::vector<TableResult>& tables,
                  const ReportMetadata& meta) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_input_error("--report '" + dir + "'", "a folder that can be created", ec.message());
  const std::string md = markdown(tables, meta);
  const std::string page = html(tables, meta);
  write_output(dir + "/report.md", md);
  write_output(dir + "/report.html", page);
}

}  // namespace coscad
