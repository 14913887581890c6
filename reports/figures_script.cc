#include "reports/figures_script.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace coscad {

std::optional<std::string> run_make_figures(const std::string& script, const std::string& dir) {
  const std::string log = dir + "/traces/make_figures.log";
  const std::string command = "python3 '" + script + "' '" + dir + "' > '" + log + "' 2>&1";
  if (std::system(command.c_str()) == 0) return std::nullopt;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace coscad
