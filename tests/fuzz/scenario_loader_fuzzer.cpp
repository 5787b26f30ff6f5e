// libFuzzer harness: the YAML scenario loader (loadScenarioText), which
// promises to throw ConfigError, listing every problem, for any bad file.
// Any other exception escaping it is a finding (libFuzzer reports it as a
// crash), as is anything the sanitizers see.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "bondline/core/config_error.hpp"
#include "bondline/scenario/scenario_parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)bondline::loadScenarioText(text, "fuzz.yaml");
  } catch (const bondline::ConfigError& error) {
    if (std::string_view(error.what()).empty()) std::abort();  // a refusal says why
  }
  return 0;
}
