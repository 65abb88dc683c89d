// The OBJ reader (tinyobjloader and our checks): success or InputError, nothing else.
#include "fuzz_input.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    kousen::readObj(kousen::fuzz::asFile(data, size, ".obj"));
  } catch (const kousen::InputError&) {
  }
  return 0;
}
