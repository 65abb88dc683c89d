// The glTF reader (tinygltf and our checks of accessors, views and the node tree): success or
// InputError, nothing else. Inputs that start like a .glb are read as one.
#include <cstring>

#include "fuzz_input.h"
#include "kousen/scene/gltf_reader.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  try {
    kousen::readGltf(kousen::fuzz::asFile(data, size, binary ? ".glb" : ".gltf"), 256 << 20);
  } catch (const kousen::InputError&) {
  }
  return 0;
}
