// libFuzzer target: fit configs in YAML (parseYamlText and the config schema) on arbitrary bytes.
// yaml-cpp parses text no one has checked, and the aliases and merge keys are built by our own
// event handler. Bad input may only raise InputError. A config that reads must read the same from
// its JSON form, and JSON text is YAML: the value's JSON dump must read back, as YAML, to the value
// nlohmann reads from it (the dump may not read when it holds what yaml-cpp refuses, a key longer
// than 1024 characters; NaN and infinities dump as null and are left out).
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "../support/fit_config_text.hpp"
#include "fuzz_check.hpp"
#include "ssch/fit/fit_config.hpp"
#include "ssch/fit/yaml_text.hpp"
#include "ssch/ssch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using Json = nlohmann::json;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Json value;
  try {
    value = ssch::fit::parseYamlText(text, "fuzz.yaml");
  } catch (const ssch::InputError&) {
    return 0;
  }
  const std::string dump = value.dump();
  const Json from_json = Json::parse(dump);
  if (from_json == value) {
    try {
      SSCH_FUZZ_CHECK(ssch::fit::parseYamlText(dump, "fuzz-dump.yaml") == from_json);
    } catch (const ssch::InputError&) {
      // what yaml-cpp refuses in JSON text (see above)
    }
  }
  std::string yaml_settings;
  try {
    yaml_settings = ssch::test::settingsText(
        ssch::fit::parseFitConfig(text, "fuzz.yaml", ssch::fit::ConfigSyntax::kYaml));
  } catch (const ssch::InputError&) {
    return 0;
  }
  SSCH_FUZZ_CHECK(ssch::test::settingsText(ssch::fit::parseFitConfig(dump, "fuzz.json")) ==
                  yaml_settings);
  return 0;
}
