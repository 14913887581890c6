// Where the program's data lives (validation specs, thesis tables, the
// benchmark kit, the report's figure list and script) and which version this
// is. A build-tree binary reads the source tree's data/; an installed one
// reads PREFIX/share/coscad (or, pip-installed, the package's coscad/data),
// found relative to the binary so that an installed tree can be moved (or
// unpacked from the .deb anywhere).
#pragma once

#include <string>

namespace coscad {

// The project version (CMakeLists project(VERSION)), e.g. "0.2.0".
const char* version();

// The data folder, in this order: the environment variable COSCAD_DATA_DIR
// (when set and not empty); data/ in the folder of the binary that holds
// this code (the Python package pip installs: coscad/data); share/coscad
// beside that binary (PREFIX/bin/coscad, or a Python module under
// PREFIX/lib/...); the source tree's data/ (build tree); the configured
// install prefix's share/coscad. Throws InputError naming what was looked
// for when none holds validation/*.toml, or when COSCAD_DATA_DIR names no
// such folder.
std::string data_dir();

// reports/make_figures.py for a data folder: DATA/reports (installed) or
// DATA/../reports (the source tree).
std::string report_script(const std::string& data);

}  // namespace coscad
