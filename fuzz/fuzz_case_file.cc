// libFuzzer target: the case-file reader (engine/case_file.h).
//
// One input is the text of a case file. It is read over the default case
// with load_case_text (toml++ parse, then every key through the registry of
// engine/case_keys.h), and a case that reads is validated as a run would
// validate it: check_case, the cam program (CamProgram) and the cam
// geometry (make_cam_geometry). No simulation is run (far too slow).
// coscad::InputError is the expected rejection; anything else escapes.
#include <string>

#include "engine/case.h"
#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "fuzz/fuzz_targets.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"
#include "reference/kinematics.h"

namespace coscad::fuzz {

int case_file_one_input(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInputBytes) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Case c;
    load_case_text(c, text, "fuzz.toml");
    check_case(c);
    const CamProgram program(c.model.program);
    const CamGeometry geometry = make_cam_geometry(c.model.cam);
    (void)program;
    (void)geometry;
  } catch (const InputError&) {
    // The reader's documented way to refuse an input.
  }
  return 0;
}

}  // namespace coscad::fuzz

#ifndef COSCAD_FUZZ_REPLAY
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return coscad::fuzz::case_file_one_input(data, size);
}
#endif
