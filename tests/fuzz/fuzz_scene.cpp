// libFuzzer target for the scene parser (sceneFromJson). Besides "parses or throws InputError",
// it checks the one property a parser and its writer owe each other: a scene that was accepted,
// saved again with sceneToJson, must be accepted again. No volume is loaded (sceneFromJson only
// parses and validates), so no file is written.
// A reproducer goes to tests/data/corpus/scene/ as NAME.json.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  vvrt::Scene scene;
  try {
    scene = vvrt::sceneFromJson(text, "fuzz.json");
  } catch (const vvrt::InputError&) {
    return 0;  // expected for bad input
  }
  // Throws (and so crashes the fuzzer) if the writer produced something the parser rejects.
  (void)vvrt::sceneFromJson(vvrt::sceneToJson(scene), "resaved.json");
  return 0;
}
