// The Mitsuba 3 importer on arbitrary text, and the Kousen loader on what it makes of it: they
// may only succeed or throw InputError.
#include <string>

#include "fuzz_input.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> warnings;
  try {
    const auto file = kousen::fuzz::asFile(data, size, ".xml");
    kousen::loadSceneFromDescription(kousen::importMitsuba(file, &warnings), file.parent_path(),
                                     &warnings);
  } catch (const kousen::InputError&) {
  }
  return 0;
}
