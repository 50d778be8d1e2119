// libFuzzer target: the option parser (Parameters::parse). The input is split at NUL bytes into
// at most 64 arguments after the program name. Any input must end in success (or --help,
// --version) or a UsageError; anything else is a finding. --scenario is dropped (the scenario
// loader has its own target, and the fuzzer must not read arbitrary files).
#include "fuzz_target.hpp"

#include <cstddef>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"fuzz"};
  std::string current;
  for (std::size_t i = 0; i < size && args.size() <= 64; ++i) {
    if (data[i] == 0) {
      args.push_back(current);
      current.clear();
    } else {
      current += static_cast<char>(data[i]);
    }
  }
  if (!current.empty() && args.size() <= 64) args.push_back(current);
  std::vector<const char*> argv;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i].rfind("--scenario", 0) == 0) {
      ++i;  // and its value
      continue;
    }
    argv.push_back(args[i].c_str());
  }
  springs::fuzz::Options options;
  std::streambuf* cout = std::cout.rdbuf(nullptr);  // --help and --version print; keep the log clean
  try {
    options.parameters.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const springs::app::UsageError&) {
  }
  std::cout.rdbuf(cout);
  return 0;
}
