// libFuzzer target: the case-file parser and validator (core/src/case_config.cpp).
// load_case reads a file, so each input is written to case.yaml in a scratch
// folder first. Any text gives a CaseConfig or one pfc::UserError, never a
// crash, a sanitizer report or another exception (a YAML or standard library
// error escaping would reach the user as "internal error").
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"

namespace {
const std::string& case_path() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/pfc-fuzz-case-XXXXXX";
    if (::mkdtemp(dir.data()) == nullptr) std::abort();
    static std::string made = dir;
    std::atexit([] {
      std::remove((made + "/case.yaml").c_str());
      ::rmdir(made.c_str());
    });
    return dir + "/case.yaml";
  }();
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = case_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
  try {
    (void)pfc::load_case(path, {{"pfc_bin", "/nonexistent-pfc-bin"}});
  } catch (const pfc::UserError&) {
  }
  return 0;
}
