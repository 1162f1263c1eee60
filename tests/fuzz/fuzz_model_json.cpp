// libFuzzer target: the JSON model loader (parseModel) on arbitrary bytes.
// Bad input may only raise InputError. A model that loads must survive what every tool does next:
// Kinematics on it, and its own serialisation must read back to the same text (modelToJson
// promises round-trip precision).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "ssch/kinematics.hpp"
#include "ssch/model_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ssch::Model model;
  try {
    model = ssch::parseModel(text, "fuzz.json");
  } catch (const ssch::InputError&) {
    return 0;
  }
  const ssch::Kinematics kinematics(model);
  const std::vector<double> q(kinematics.jointCount(), 0.0);
  std::vector<ssch::Pose> world(kinematics.frameCount());
  kinematics.worldPoses(q, world);
  const std::string once = ssch::modelToJson(model);
  const std::string twice = ssch::modelToJson(ssch::parseModel(once, "fuzz-roundtrip.json"));
  SSCH_FUZZ_CHECK(once == twice);
  return 0;
}
