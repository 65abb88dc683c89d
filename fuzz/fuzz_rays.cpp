// The rays.md batch and hit readers.
#include "fuzz_input.h"
#include "kousen/rays/ray_batch.h"
#include "kousen/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = kousen::fuzz::asFile(data, size, ".rays");
  try {
    kousen::readRays(path);
  } catch (const kousen::InputError&) {
  }
  try {
    kousen::readHits(path);
  } catch (const kousen::InputError&) {
  }
  return 0;
}
