// Docs that match the code: every file path cited in the sources and docs
// exists inside the repository, protocols/README.md gives the codec's protocol
// version, docs/trace-format.md the trace format, and every name a registry
// knows (drag laws, void fraction models, coupling schemes, transports) is
// listed in the doc that tells users what they can choose.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../../coupler/trace/trace_layout.hpp"  // internal to pfc_trace: the format name
#include "pfc/models/drag_law.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path kRoot = fs::weakly_canonical(PFC_SOURCE_DIR);

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Text files of the repository that may cite paths: sources, docs, build and
// scripts; not build folders, hidden folders or the outputs of runs.
std::vector<fs::path> cited_from() {
  static const std::set<std::string> extensions = {".cpp", ".hpp",   ".h",    ".C",  ".H",
                                                   ".md",  ".cmake", ".yaml", ".py", ".txt"};
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (it->is_directory()) {
      if (name.front() == '.' || fs::exists(p / "CMakeCache.txt") || name == "run" || name == "postProcessing")
        it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || it->file_size() > (std::uintmax_t{1} << 20)) continue;
    const std::string folder = p.parent_path().filename().string();
    if (extensions.count(p.extension().string()) || folder == "scripts" || name == "check") files.push_back(p);
  }
  return files;
}

bool inside(const fs::path& p) {
  const auto rel = fs::weakly_canonical(p).lexically_relative(kRoot);
  return !rel.empty() && rel.native().rfind("..", 0) != 0;
}

// "file:line: 'path' ..." for every cited path that is not a file or folder of the repository.
std::vector<std::string> missing_citations() {
  // A *.md name, or a path under one of the repository's top folders.
  static const std::regex cited(
      R"((?:\.\./|\./)*(?:[A-Za-z0-9_+-]+/)*[A-Za-z0-9_+-]+\.md\b|)"
      R"(\b(?:docs|protocols|core|coupler|fluid_adapter|dem_adapter|replay|test_participants|tests|cases|benchmarks|scripts|cmake)/[A-Za-z0-9_./+-]*[A-Za-z0-9_+])");
  std::vector<std::string> problems;
  for (const fs::path& file : cited_from()) {
    std::istringstream text(read(file));
    int number = 0;
    for (std::string line; std::getline(text, line);) {
      ++number;
      for (auto m = std::sregex_iterator(line.begin(), line.end(), cited); m != std::sregex_iterator(); ++m) {
        const std::size_t begin = static_cast<std::size_t>(m->position()), end = begin + m->length();
        const char before = begin > 0 ? line[begin - 1] : ' ', after = end < line.size() ? line[end] : ' ';
        // Part of a longer word, a URL, an include path, a glob, a template or a variable.
        if (std::isalnum(static_cast<unsigned char>(before)) ||
            std::string("_/.${<:-").find(before) != std::string::npos ||
            std::string("*{<$").find(after) != std::string::npos)
          continue;
        const std::string path = m->str();
        const fs::path here = file.parent_path() / path, top = kRoot / path;
        const bool found_here = fs::exists(here) && inside(here), found_top = fs::exists(top);
        if (found_here || found_top) continue;
        const std::string where = fs::relative(file, kRoot).string() + ":" + std::to_string(number) + ": ";
        problems.push_back(
            where + "'" + path + "' " +
            (fs::exists(here) ? "is outside the repository (a clone alone has no such file)" : "does not exist"));
      }
    }
  }
  return problems;
}

TEST(DocsDrift, EveryCitedPathIsAFileOfTheRepository) {
  const auto problems = missing_citations();
  std::string list;
  for (const auto& p : problems) list += "  " + p + "\n";
  EXPECT_TRUE(problems.empty()) << problems.size()
                                << " cited paths to fix (correct the path, or bring the file into the repository):\n"
                                << list;
}

TEST(DocsDrift, TheProtocolReadmeGivesTheCodecsVersion) {
  const std::string readme = read(kRoot / "protocols/README.md");
  const std::string version = std::to_string(pfc::protocol::kVersion);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(readme, m, std::regex(R"(^# pfc wire protocol, version (\d+))"))) << "title changed";
  EXPECT_EQ(m[1], version) << "protocols/README.md's title";
  ASSERT_TRUE(std::regex_search(readme, m, std::regex(R"(\| version \| u16 \| protocol version, (\d+) \|)")))
      << "header table row of the version changed";
  EXPECT_EQ(m[1], version) << "protocols/README.md's header table";
  ASSERT_TRUE(std::regex_search(readme, m, std::regex(R"(a version other than (\d+))")));
  EXPECT_EQ(m[1], version) << "protocols/README.md's list of refused headers";
}

TEST(DocsDrift, TheTraceFormatDocGivesTheWritersFormat) {
  const std::string doc = read(kRoot / "docs/trace-format.md");
  const std::string format = pfc::trace::detail::kFormat;
  EXPECT_NE(doc.find("# Trace file format (`" + format + "`)"), std::string::npos) << format;
  EXPECT_NE(doc.find("always `" + format + "`"), std::string::npos) << format;
}

// Every name appears in the doc as `name`.
void expect_listed(const std::vector<std::string>& names, const std::string& doc, const std::string& what) {
  ASSERT_FALSE(names.empty()) << what;
  const std::string text = read(kRoot / doc);
  for (const auto& name : names)
    EXPECT_NE(text.find("`" + name + "`"), std::string::npos) << what << " '" << name << "' is not in " << doc;
}

TEST(DocsDrift, EveryRegisteredNameIsInItsDoc) {
  expect_listed(pfc::models::drag_law_names(), "docs/drag-laws.md", "drag law");
  expect_listed(pfc::scheduler::coupling_scheme_names(), "docs/case-file.md", "coupling scheme");
  expect_listed(pfc::transport::transport_names(), "docs/case-file.md", "transport");
  // The void fraction models live in the OpenFOAM adapter, which unit tests do
  // not link: their names are read from its registry table.
  const std::string registry = read(kRoot / "fluid_adapter/voidfraction/voidFractionModel.C");
  std::vector<std::string> models;
  const std::regex entry(R"re(\{"(\w+)", &make_\w+\})re");
  for (auto m = std::sregex_iterator(registry.begin(), registry.end(), entry); m != std::sregex_iterator(); ++m)
    models.push_back((*m)[1]);
  expect_listed(models, "docs/fluid-adapter.md", "void fraction model");
}

}  // namespace
