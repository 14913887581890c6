#include "reports/tornado_chart.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/output_file.h"
#include "engine/resources.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '<') out += "&lt;";
    else if (ch == '>') out += "&gt;";
    else if (ch == '&') out += "&amp;";
    else out += ch;
  }
  return out;
}

void write_charts(const std::string& dir, const nlohmann::json& study, const std::string& title) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_input_error("--plot", "a folder that can be created", "'" + dir + "' (" + ec.message() + ")");
  write_output(dir + "/sensitivity.json", study.dump(1) + "\n");
  const std::string script =
      (std::filesystem::path(report_script(data_dir())).parent_path() / "tornado_charts.py").string();
  const std::string log = dir + "/tornado_charts.log";
  const std::string command = "python3 '" + script + "' '" + dir + "' > '" + log + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error("drawing the tornado charts failed (python3-matplotlib?): " + text.str());
  }
  std::ifstream index(dir + "/figures/index.json");
  const nlohmann::json drawn = nlohmann::json::parse(index);
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>" + title +
                     "</title></head>\n<body>\n<h1>" + title + "</h1>\n<p>The study's numbers: "
                     "<a href=\"sensitivity.json\">sensitivity.json</a>.</p>\n";
  for (const nlohmann::json& f : drawn) {
    const std::string name = html_escape(f["criterion"].get<std::string>());
    const std::string png = f["png"].get<std::string>(), svg = f["svg"].get<std::string>();
    html += "<h2 id=\"" + name + "\">" + name + "</h2>\n<p><img src=\"" + png + "\" alt=\"" + name +
            "\"></p>\n<p><a href=\"" + svg + "\">SVG</a></p>\n";
  }
  html += "</body>\n</html>\n";
  write_output(dir + "/report.html", html);
}

}  // namespace

void write_tornado_charts(const std::string& dir, const nlohmann::json& study) {
  write_charts(dir, study, "Local sensitivity: elasticities");
}

void write_morris_charts(const std::string& dir, const nlohmann::json& study) {
  write_charts(dir, study, "Morris screening over tolerance ranges");
}

}  // namespace coscad
