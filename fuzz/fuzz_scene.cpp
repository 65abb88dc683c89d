// The scene parser on arbitrary text: it may only succeed or throw InputError.
#include <string>

#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> warnings;
  try {
    kousen::loadSceneFromText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json",
                              "/nonexistent-kousen-fuzz", &warnings);
  } catch (const kousen::InputError&) {
  }
  return 0;
}
