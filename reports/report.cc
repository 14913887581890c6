#include "reports/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>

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

// Markdown table cells: a '|' would end the cell.
std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string percent(const CheckResult& c) {
  if (!c.relative_deviation) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100.0 * *c.relative_deviation);
  return buf;
}

std::string percentile_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "p%.1f", p);
  return buf;
}

std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// What coscad computed, as a reader scans it: for a band check the band
// and the median (the thesis value's percentile has a column of its own).
std::string computed_text(const CheckResult& c) {
  if (c.band_low && c.band_high) {
    return "[" + short_number(*c.band_low) + ", " + short_number(*c.band_high) + "]" +
           (c.median ? ", median " + short_number(*c.median) : "");
  }
  return c.computed;
}

std::string percentile_cell(const CheckResult& c) { return c.percentile ? percentile_text(*c.percentile) : ""; }

struct Totals {
  std::size_t passed = 0, failed = 0, explained = 0;
};

Totals totals(const std::vector<CheckResult>& checks) {
  Totals t;
  for (const CheckResult& c : checks) (c.passed ? t.passed : c.explained ? t.explained : t.failed) += 1;
  return t;
}

Totals totals(const std::vector<TableResult>& tables) {
  Totals t;
  for (const TableResult& r : tables) {
    const Totals x = totals(r.checks);
    t.passed += x.passed, t.failed += x.failed, t.explained += x.explained;
  }
  return t;
}

// The largest deviation of a table: the largest |relative deviation| of its
// value checks, and of its band checks the percentile farthest from the
// median; each with the check it belongs to.
std::string largest_deviation(const TableResult& r) {
  const CheckResult* dev = nullptr;
  const CheckResult* pct = nullptr;
  for (const CheckResult& c : r.checks) {
    if (c.percentile) {
      if (!pct || std::abs(*c.percentile - 50.0) > std::abs(*pct->percentile - 50.0)) pct = &c;
    } else if (c.relative_deviation) {
      if (!dev || std::abs(*c.relative_deviation) > std::abs(*dev->relative_deviation)) dev = &c;
    }
  }
  std::string s;
  const std::string prefix = r.id + ".";
  auto name = [&](const CheckResult& c) { return c.id.rfind(prefix, 0) == 0 ? c.id.substr(prefix.size()) : c.id; };
  if (dev) s = percent(*dev) + " (" + name(*dev) + ")";
  if (pct) s += (s.empty() ? "" : "; ") + percentile_text(*pct->percentile) + " (" + name(*pct) + ")";
  return s;
}

// The explanations and tolerance reasons of a table, each listed once under
// it; rows refer to them by number ([1]) and letter ([a]).
struct Notes {
  std::vector<std::string> explanations, reasons;

  static std::size_t index_of(std::vector<std::string>& list, const std::string& s) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (list[i] == s) return i;
    }
    list.push_back(s);
    return list.size() - 1;
  }
  std::string explanation_mark(const CheckResult& c) {
    return "[" + std::to_string(index_of(explanations, c.explanation) + 1) + "]";
  }
  std::string reason_mark(const CheckResult& c);
};

std::string verdict_text(const CheckResult& c, Notes& notes) {
  if (c.passed) return "pass";
  if (c.explained) return "explained " + notes.explanation_mark(c);
  return "FAIL" + (c.explanation.empty() ? std::string() : " " + notes.explanation_mark(c));
}


constexpr const char* kVerdictWords =
    "Verdicts: pass; FAIL; explained (a thesis value the model does not reproduce, with the reason in its spec: "
    "neither passed nor failed; the closing line of `coscad validate` counts these as skipped). Band checks give "
    "the 2.5-97.5 % band of the Monte Carlo realisations, their median, and the thesis value's percentile among "
    "them. Each tolerance reason ([a]) and explanation ([1]) is written once, under its table.";

constexpr const char* kJointIntro =
    "The thesis ran one lift-error realisation through every table of a family. Each family's cases are run over "
    "the same realisations; the distance of a set of values to a reference set is the sum over the family's values "
    "of min(|relative deviation|, 1)^2, realisations rounded to the thesis's printed decimals. The thesis passes "
    "when its distance to our nearest realisation lies below the 95th percentile of our realisations' distances to "
    "their nearest other realisation (leave one out).";

std::string mark_text(std::size_t i) {
  std::string mark = "[";
  if (i >= 26) mark += static_cast<char>('a' + i / 26 - 1);
  mark += static_cast<char>('a' + i % 26);
  return mark + "]";
}

std::string Notes::reason_mark(const CheckResult& c) {
  return c.tolerance.reason.empty() ? "" : mark_text(index_of(reasons, c.tolerance.reason));
}

bool is_family_figure(const ReportFigure& f, const std::vector<JointFamilyResult>& joint) {
  for (const JointFamilyResult& j : joint) {
    for (const JointFigureRequest& g : j.figures) {
      if (g.name == f.name) return true;
    }
  }
  return false;
}

// A family's drawn figures, each with the thesis's description of its own.
std::vector<std::pair<const ReportFigure*, std::string>> family_figures(const JointFamilyResult& j,
                                                                         const ReportMetadata& m) {
  std::vector<std::pair<const ReportFigure*, std::string>> out;
  for (const JointFigureRequest& g : j.figures) {
    for (const ReportFigure& f : m.figures) {
      if (f.name == g.name) out.emplace_back(&f, g.thesis.empty() ? "" : "Thesis: " + g.thesis);
    }
  }
  return out;
}

std::string joint_value(double x) { return std::isfinite(x) ? short_number(x) : "missing"; }

std::string joint_deviation(const JointValue& v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * v.deviation);
  return std::abs(v.deviation) >= 1.0 ? std::string(buf) + " (capped)" : std::string(buf);
}

std::string markdown_joint(const std::vector<JointFamilyResult>& joint, const ReportMetadata& m) {
  if (joint.empty()) return "";
  std::ostringstream o;
  o << "## Joint suite: one realisation per family\n\n" << kJointIntro << "\n\n";
  for (const JointFamilyResult& j : joint) {
    o << "### " << j.id << " " << j.title << "\n\n"
      << "Spec: `data/validation/" << j.spec_file << "`. " << j.why << "\n\n"
      << "**" << (j.check.passed ? "pass" : "FAIL") << "**: " << j.check.computed << ".\n\n";
    for (const auto& [f, thesis] : family_figures(j, m)) {
      o << "![" << f->title << "](" << f->file << ")\n\n" << f->title << (thesis.empty() ? "" : ". " + thesis)
        << "\n\n";
    }
    o << "| value | quantity | thesis | best realisation | deviation | same value printed in |\n"
      << "|---|---|---|---|---|---|\n";
    for (const JointValue& v : j.values) {
      o << "| " << v.id << " | `" << v.quantity << "` | " << v.reference << " | " << joint_value(v.best) << " | "
        << joint_deviation(v) << " | " << v.also << " |\n";
    }
    o << "\n";
  }
  return o.str();
}

std::string html_joint(const std::vector<JointFamilyResult>& joint, const ReportMetadata& m) {
  if (joint.empty()) return "";
  std::ostringstream o;
  o << "<h2 id=\"joint\">Joint suite: one realisation per family</h2>\n<p>" << html_escape(kJointIntro) << "</p>\n";
  for (const JointFamilyResult& j : joint) {
    o << "<h3 id=\"" << html_escape(j.id) << "\">" << html_escape(j.id + " " + j.title) << "</h3>\n"
      << "<p>Spec: <code>data/validation/" << html_escape(j.spec_file) << "</code>. " << html_escape(j.why)
      << "</p>\n<p class=\"" << (j.check.passed ? "pass" : "fail") << "\"><strong>"
      << (j.check.passed ? "pass" : "FAIL") << "</strong>: " << html_escape(j.check.computed) << ".</p>\n";
    for (const auto& [f, thesis] : family_figures(j, m)) {
      o << "<figure class=\"small\"><img src=\"" << html_escape(f->file) << "\" alt=\"" << html_escape(f->title)
        << "\" width=\"600\"><figcaption>" << html_escape(f->title)
        << (thesis.empty() ? "" : "<br><em>" + html_escape(thesis) + "</em>") << "</figcaption></figure>\n";
    }
    o << "<table><tr><th>value</th><th>quantity</th><th>thesis</th><th>best realisation</th><th>deviation</th>"
      << "<th>same value printed in</th></tr>\n";
    for (const JointValue& v : j.values) {
      const char* cls = std::abs(v.deviation) <= 0.10 ? "pass" : std::abs(v.deviation) <= 0.25 ? "explained" : "fail";
      o << "<tr class=\"" << cls << "\"><td>" << html_escape(v.id) << "</td><td><code>" << html_escape(v.quantity)
        << "</code></td><td class=\"num\">" << html_escape(v.reference) << "</td><td class=\"num\">"
        << joint_value(v.best) << "</td><td class=\"num\">" << joint_deviation(v) << "</td><td>"
        << html_escape(v.also) << "</td></tr>\n";
    }
    o << "</table>\n";
  }
  return o.str();
}

std::string markdown(const std::vector<TableResult>& tables, const std::vector<JointFamilyResult>& joint,
                     const ReportMetadata& m) {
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
  o << kVerdictWords << "\n\n"
    << "## Summary\n\n"
    << "| table | suite | passed | failed | explained | largest deviation |\n|---|---|---|---|---|---|\n";
  for (const TableResult& r : tables) {
    const Totals x = totals(r.checks);
    o << "| " << md_cell(r.id + " " + r.title) << " | " << r.suite << " | " << x.passed << " | "
      << (x.failed ? "**" + std::to_string(x.failed) + "**" : "0") << " | " << x.explained << " | "
      << md_cell(largest_deviation(r)) << " |\n";
  }
  o << "\n" << markdown_joint(joint, m);
  bool any_figure = !m.figures_problem.empty();
  for (const ReportFigure& f : m.figures) any_figure |= !is_family_figure(f, joint);
  if (any_figure) {
    o << "## Figures\n\n";
    if (!m.figures_problem.empty()) o << "*" << m.figures_problem << "*\n\n";
    for (const ReportFigure& f : m.figures) {
      if (!is_family_figure(f, joint)) o << "![" << f.title << "](" << f.file << ")\n\n" << f.title << "\n\n";
    }
  }
  for (const TableResult& r : tables) {
    Notes notes;
    std::ostringstream rows;
    for (const CheckResult& c : r.checks) {
      const std::string v = verdict_text(c, notes);
      rows << "| " << md_cell(c.id) << " | `" << c.quantity << "` | " << md_cell(c.reference) << " | "
           << md_cell(computed_text(c)) << " | " << percent(c) << " | " << percentile_cell(c) << " | "
           << md_cell(describe_tolerance(c.tolerance) + " " + notes.reason_mark(c)) << " | "
           << (c.passed || c.explained ? v : "**" + v + "**") << " |\n";
    }
    o << "## " << r.id << " " << r.title << "\n\n"
      << "Spec: `data/validation/" << r.spec_file << "`\n\n"
      << "| check | quantity | thesis | coscad | deviation | percentile | tolerance | verdict |\n"
      << "|---|---|---|---|---|---|---|---|\n"
      << rows.str() << "\n";
    for (std::size_t i = 0; i < notes.reasons.size(); ++i) o << "- " << mark_text(i) << " " << notes.reasons[i] << "\n";
    for (std::size_t i = 0; i < notes.explanations.size(); ++i) {
      o << "- [" << i + 1 << "] " << notes.explanations[i] << "\n";
    }
    o << "\n";
  }
  return o.str();
}

std::string html(const std::vector<TableResult>& tables, const std::vector<JointFamilyResult>& joint,
                 const ReportMetadata& m) {
  const Totals t = totals(tables);
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<title>" << html_escape(m.title) << "</title><style>"
    << "body{font-family:sans-serif;margin:2em;max-width:90em}"
    << "table{border-collapse:collapse;margin-bottom:1em;font-size:90%}"
    << "td,th{border:1px solid #bbb;padding:3px 6px}th{background:#eee}"
    << "td.num{text-align:right}.fail{background:#fdd}.pass{background:#dfd}.explained{background:#ffd}"
    << "ol.notes,ul.notes{font-size:90%;margin-top:0}figure.small{display:inline-block;vertical-align:top;width:600px;margin:0 1em 1em 0;font-size:90%}"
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
  o << "<p>" << html_escape(kVerdictWords) << "</p>\n";
  bool any_figure = !m.figures_problem.empty();
  for (const ReportFigure& f : m.figures) any_figure |= !is_family_figure(f, joint);
  o << "<h2 id=\"summary\">Summary</h2>\n<table><tr><th>table</th><th>suite</th><th>passed</th><th>failed</th>"
    << "<th>explained</th><th>largest deviation</th></tr>\n";
  for (const TableResult& r : tables) {
    const Totals x = totals(r.checks);
    o << "<tr class=\"" << (x.failed ? "fail" : x.explained ? "explained" : "pass") << "\"><td><a href=\"#"
      << html_escape(r.id) << "\">" << html_escape(r.id + " " + r.title) << "</a></td><td>" << html_escape(r.suite)
      << "</td><td class=\"num\">" << x.passed << "</td><td class=\"num\">" << x.failed << "</td><td class=\"num\">"
      << x.explained << "</td><td>" << html_escape(largest_deviation(r)) << "</td></tr>\n";
  }
  o << "</table>\n";
  if (!joint.empty()) o << "<p><a href=\"#joint\">Joint suite</a></p>\n";
  if (any_figure) o << "<p><a href=\"#figures\">Figures</a></p>\n";
  o << html_joint(joint, m);
  if (any_figure) {
    o << "<h2 id=\"figures\">Figures</h2>\n";
    if (!m.figures_problem.empty()) o << "<p><em>" << html_escape(m.figures_problem) << "</em></p>\n";
    for (const ReportFigure& f : m.figures) {
      if (is_family_figure(f, joint)) continue;
      o << "<figure><img src=\"" << html_escape(f.file) << "\" alt=\"" << html_escape(f.title)
        << "\" width=\"900\"><figcaption>" << html_escape(f.title) << "</figcaption></figure>\n";
    }
  }
  for (const TableResult& r : tables) {
    Notes notes;
    std::ostringstream rows;
    for (const CheckResult& c : r.checks) {
      rows << "<tr class=\"" << verdict(c) << "\"><td>" << html_escape(c.id) << "</td><td><code>"
           << html_escape(c.quantity) << "</code></td><td>" << html_escape(c.provenance) << "</td><td class=\"num\">"
           << html_escape(c.reference) << "</td><td class=\"num\">" << html_escape(computed_text(c))
           << "</td><td class=\"num\">" << percent(c) << "</td><td class=\"num\">" << percentile_cell(c)
           << "</td><td>" << html_escape(describe_tolerance(c.tolerance) + " " + notes.reason_mark(c)) << "</td><td>"
           << html_escape(verdict_text(c, notes)) << "</td></tr>\n";
    }
    o << "<h2 id=\"" << html_escape(r.id) << "\">" << html_escape(r.id + " " + r.title) << "</h2>\n"
      << "<p>Spec: <code>data/validation/" << html_escape(r.spec_file) << "</code></p>\n"
      << "<table><tr><th>check</th><th>quantity</th><th>provenance</th><th>thesis</th><th>coscad</th>"
      << "<th>deviation</th><th>percentile</th><th>tolerance</th><th>verdict</th></tr>\n"
      << rows.str() << "</table>\n";
    if (!notes.reasons.empty() || !notes.explanations.empty()) {
      o << "<ul class=\"notes\">";
      for (std::size_t i = 0; i < notes.reasons.size(); ++i) {
        o << "<li>" << mark_text(i) << " " << html_escape(notes.reasons[i]) << "</li>";
      }
      for (std::size_t i = 0; i < notes.explanations.size(); ++i) {
        o << "<li>[" << i + 1 << "] " << html_escape(notes.explanations[i]) << "</li>";
      }
      o << "</ul>\n";
    }
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace

void write_report(const std::string& dir, const std::vector<TableResult>& tables, const ReportMetadata& meta,
                  const std::vector<JointFamilyResult>& joint) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_input_error("--report '" + dir + "'", "a folder that can be created", ec.message());
  const std::string md = markdown(tables, joint, meta);
  const std::string page = html(tables, joint, meta);
  write_output(dir + "/report.md", md);
  write_output(dir + "/report.html", page);
}

}  // namespace coscad
