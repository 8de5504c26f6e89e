// libFuzzer target for the transfer-function parser (TransferFunction::fromJson). An accepted
// function, written again with toJson, must be accepted again with as many control points:
// the parser and the writer must agree.
// A reproducer goes to tests/data/corpus/tf/ as NAME.json.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/transfer_function.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vvrt::TransferFunction tf;
  try {
    tf = vvrt::TransferFunction::fromJson(text, "fuzz.json");
  } catch (const vvrt::InputError&) {
    return 0;  // expected for bad input
  }
  // Throws (and so crashes the fuzzer) if the writer produced something the parser rejects.
  const vvrt::TransferFunction again = vvrt::TransferFunction::fromJson(tf.toJson(), "resaved.json");
  if (again.points().size() != tf.points().size()) std::abort();
  return 0;
}
