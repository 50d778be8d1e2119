// libFuzzer target: the scenario loader (Parameters::load_scenario_text: depth limit, TOML parse,
// every key's type and range). Any input must end in success or a UsageError; anything else (a
// crash, another exception, a sanitizer report) is a finding.
#include "fuzz_target.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  springs::fuzz::Options options;
  try {
    options.parameters.load_scenario_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const springs::app::UsageError&) {
  }
  return 0;
}
