// The PLY reader: success or InputError, nothing else, and no allocation beyond the input.
#include "fuzz_input.h"
#include "kousen/scene/ply_reader.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    kousen::readPly(kousen::fuzz::asFile(data, size, ".ply"));
  } catch (const kousen::InputError&) {
  }
  return 0;
}
