#include "engine/resources.h"

#include <cstdlib>
#include <dlfcn.h>
#include <filesystem>
#include <system_error>

#include "reference/input_error.h"

namespace coscad {
namespace {

namespace fs = std::filesystem;

bool holds_data(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "validation", ec);
}

// The file (executable or shared object) this function was loaded from.
fs::path this_binary() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&this_binary), &info) != 0 && info.dli_fname && *info.dli_fname) {
    std::error_code ec;
    fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) return p;
  }
  std::error_code ec;
  return fs::canonical("/proc/self/exe", ec);
}

}  // namespace

const char* version() { return COSCAD_VERSION_STRING; }

std::string data_dir() {
  if (const char* env = std::getenv("COSCAD_DATA_DIR"); env && *env) {
    if (!holds_data(env)) {
      throw_input_error("COSCAD_DATA_DIR", "a folder holding validation/*.toml", std::string("'") + env + "'");
    }
    return env;
  }
  // PREFIX/bin/coscad is one level below PREFIX; a Python module at
  // PREFIX/lib/python3/dist-packages/coscad/ four: walk up a few levels.
  const fs::path binary = this_binary();
  if (!binary.empty()) {
    fs::path dir = binary.parent_path();
    // A pip-installed module carries the data in its package (setup.py):
    // site-packages/coscad/data beside site-packages/coscad/_coscad*.so.
    if (holds_data(dir / "data")) return (dir / "data").string();
    for (int up = 0; up < 5 && !dir.empty(); ++up, dir = dir.parent_path()) {
      if (holds_data(dir / "share" / "coscad")) return (dir / "share" / "coscad").string();
      if (dir == dir.root_path()) break;
    }
  }
  if (holds_data(COSCAD_SOURCE_DATA_DIR)) return COSCAD_SOURCE_DATA_DIR;
  if (holds_data(COSCAD_INSTALL_DATA_DIR)) return COSCAD_INSTALL_DATA_DIR;
  throw_input_error("data folder",
                    "data/ or share/coscad beside the program, " COSCAD_SOURCE_DATA_DIR ", " COSCAD_INSTALL_DATA_DIR
                    " or a folder named by COSCAD_DATA_DIR, holding validation/*.toml",
                    "none of them");
}

std::string report_script(const std::string& data) {
  const fs::path installed = fs::path(data) / "reports" / "make_figures.py";
  std::error_code ec;
  if (fs::exists(installed, ec)) return installed.string();
  return (fs::path(data) / ".." / "reports" / "make_figures.py").lexically_normal().string();
}

}  // namespace coscad
