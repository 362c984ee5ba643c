// Loading and validating the case file (format: docs/case-file.md).
//
// The file is checked completely before anything starts: every problem is
// collected, then reported together in one UserError, one line per problem:
//   <file>:<line>:<col>: <key path>: <what is wrong>; <what is expected>
// so a user fixes a broken case in one pass instead of one error per run.
#include "pfc/core/case_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>
#include <xxhash.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "pfc/core/user_error.hpp"
#include "pfc/transport/transport_registry.hpp"
#include "pfc/transport/transport_section.hpp"

namespace fs = std::filesystem;

namespace pfc {
namespace {

using Vars = std::vector<std::pair<std::string, std::string>>;

constexpr long long kFormatVersion = 1;
const std::vector<std::string> kRoles{"fluid", "dem", "body"};
// The coupling schemes of the coupler's scheme registry
// (coupler/scheduler/coupling_scheme_registry.cpp), which lives above the core
// and so cannot be asked here; a unit test holds the two lists together.
const std::vector<std::string> kSchemes{"serial_staggered"};
// A ratio such as window/dt counts as an integer when it is within this
// relative distance of one: decimal time steps (1e-5) are not exact in binary.
constexpr double kRatioTolerance = 1e-9;

// ---------------------------------------------------------------------------
// Collecting problems

class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}

  void add(const YAML::Mark& mark, const std::string& key_path, const std::string& what, const std::string& fix) {
    // yaml-cpp marks are 0-based; editors and compilers count from 1.
    const int line = mark.is_null() ? 0 : mark.line;
    const int column = mark.is_null() ? 0 : mark.column;
    problems_.push_back(
        {line, column, fmt::format("{}:{}:{}: {}: {}; {}", file_, line + 1, column + 1, key_path, what, fix)});
  }

  void throw_if_any() {
    if (problems_.empty()) return;
    // In file order: the reader walks the file top to bottom while fixing it.
    std::stable_sort(problems_.begin(), problems_.end(), [](const Problem& a, const Problem& b) {
      return std::tie(a.line, a.column) < std::tie(b.line, b.column);
    });
    std::string message;
    for (const auto& p : problems_) {
      if (!message.empty()) message += '\n';
      message += p.text;
    }
    throw UserError(message);
  }

 private:
  struct Problem {
    int line;
    int column;
    std::string text;
  };
  std::string file_;
  std::vector<Problem> problems_;
};

// A value of the file with what messages about it need: where it is and its key path.
struct Item {
  YAML::Node node;
  YAML::Mark mark;
  std::string path;  // e.g. participants[1].dt
};

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return fmt::format("'{}'", node.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "empty";
  }
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::vector<std::string> quoted;
  for (const auto& w : words) quoted.push_back("'" + w + "'");
  return fmt::format("{}", fmt::join(quoted, ", "));
}

// ---------------------------------------------------------------------------
// Suggestions for misspelled names

// Optimal string alignment distance (Levenshtein plus swapped neighbours), case-insensitive:
// the usual typos are a missing, extra, wrong or swapped letter, or wrong case.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The candidate `word` was probably meant to be, if one is close enough to be a typo.
std::optional<std::string> closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = SIZE_MAX;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    // Short names tolerate fewer edits, or every short word would match.
    const std::size_t allowed = c.size() <= 3 ? 1 : c.size() <= 6 ? 2 : 3;
    if (d <= allowed && d < c.size() && d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

// "did you mean 'x'? " when a candidate is close, else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const auto c = closest(word, candidates);
  return c ? fmt::format("did you mean '{}'? ", *c) : std::string();
}

// ---------------------------------------------------------------------------
// Reading values

// A mapping of the file with a fixed set of allowed keys. Unknown and repeated
// keys are reported when it is built (yaml-cpp accepts repeated keys silently).
class MapView {
 public:
  MapView(const Item& item, std::vector<std::string> known, const std::string& expected, Problems& problems)
      : item_(item), known_(std::move(known)), problems_(problems) {
    if (!item.node.IsMap()) {
      problems.add(item.mark, display_path(), fmt::format("{} is not a mapping", describe(item.node)),
                   "expected " + expected);
      return;
    }
    valid_ = true;
    for (auto it = item.node.begin(); it != item.node.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      if (!key.IsScalar()) {
        problems.add(key.Mark(), display_path(), "a key is not a plain name",
                     "write keys as words: " + fmt::format("{}", fmt::join(known_, ", ")));
        continue;
      }
      const std::string name = key.Scalar();
      if (std::find(known_.begin(), known_.end(), name) == known_.end()) {
        const auto suggestion = closest(name, known_);
        problems.add(key.Mark(), child_path(name), "unknown key",
                     suggestion ? fmt::format("did you mean '{}'?", *suggestion)
                                : fmt::format("known keys here: {}", fmt::join(known_, ", ")));
        continue;
      }
      if (const auto first = entries_.find(name); first != entries_.end()) {
        problems.add(key.Mark(), child_path(name),
                     fmt::format("key given twice (first on line {})", first->second.key_mark.line + 1),
                     "keep only one");
        continue;
      }
      // A key without value (`dt:`) has a null node, sometimes without a mark: point at the key then.
      const YAML::Mark value_mark = value.Mark().is_null() || value.IsNull() ? key.Mark() : value.Mark();
      entries_.emplace(name, Entry{key.Mark(), Item{value, value_mark, child_path(name)}});
    }
  }

  bool valid() const { return valid_; }

  // The value of an optional key; nothing when absent.
  std::optional<Item> get(const std::string& key) const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) return std::nullopt;
    return it->second.item;
  }

  // The value of a required key; reports it when absent (if the mapping itself is valid).
  std::optional<Item> require(const std::string& key, const std::string& how_to_add) const {
    auto value = get(key);
    if (!value && valid_) problems_.add(item_.mark, child_path(key), "missing required key", how_to_add);
    return value;
  }

  std::string child_path(const std::string& key) const { return item_.path.empty() ? key : item_.path + "." + key; }

 private:
  struct Entry {
    YAML::Mark key_mark;
    Item item;
  };
  std::string display_path() const { return item_.path.empty() ? "(top level)" : item_.path; }

  Item item_;
  std::vector<std::string> known_;
  Problems& problems_;
  bool valid_ = false;
  std::map<std::string, Entry> entries_;
};

std::optional<std::string> read_string(const Item& item, const std::string& expected, Problems& problems) {
  if (item.node.IsScalar()) return item.node.Scalar();
  problems.add(item.mark, item.path, fmt::format("{} is not text", describe(item.node)), "expected " + expected);
  return std::nullopt;
}

std::optional<std::string> read_nonempty_string(const Item& item, const std::string& expected, Problems& problems) {
  auto value = read_string(item, expected, problems);
  if (value && value->empty()) {
    problems.add(item.mark, item.path, "is empty", "expected " + expected);
    return std::nullopt;
  }
  return value;
}

std::optional<double> parse_double(std::string text) {
  if (!text.empty() && text[0] == '+') text.erase(0, 1);  // from_chars rejects the '+' YAML allows
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string text) {
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

// A number > 0 (durations, time steps).
std::optional<double> read_positive_number(const Item& item, const std::string& expected, Problems& problems) {
  const auto value = item.node.IsScalar() ? parse_double(item.node.Scalar()) : std::nullopt;
  if (!value) {
    problems.add(item.mark, item.path, fmt::format("{} is not a number", describe(item.node)), "expected " + expected);
    return std::nullopt;
  }
  if (*value <= 0) {
    problems.add(item.mark, item.path, fmt::format("{} is not > 0", item.node.Scalar()), "expected " + expected);
    return std::nullopt;
  }
  return value;
}

std::optional<long long> read_integer(const Item& item, long long min, long long max, const std::string& expected,
                                      Problems& problems) {
  const auto value = item.node.IsScalar() ? parse_integer(item.node.Scalar()) : std::nullopt;
  if (!value) {
    problems.add(item.mark, item.path, fmt::format("{} is not an integer", describe(item.node)),
                 "expected " + expected);
    return std::nullopt;
  }
  if (*value < min || *value > max) {
    problems.add(item.mark, item.path, fmt::format("{} is out of range [{}, {}]", *value, min, max),
                 "expected " + expected);
    return std::nullopt;
  }
  return value;
}

std::optional<bool> read_bool(const Item& item, Problems& problems) {
  bool value = false;
  if (item.node.IsScalar() && YAML::convert<bool>::decode(item.node, value)) return value;
  problems.add(item.mark, item.path, fmt::format("{} is not a boolean", describe(item.node)), "expected true or false");
  return std::nullopt;
}

// The elements of a list, each as an Item with its own path (`args[2]`).
std::optional<std::vector<Item>> read_list(const Item& item, const std::string& expected, Problems& problems) {
  if (!item.node.IsSequence()) {
    problems.add(item.mark, item.path, fmt::format("{} is not a list", describe(item.node)), "expected " + expected);
    return std::nullopt;
  }
  std::vector<Item> elements;
  for (std::size_t i = 0; i < item.node.size(); ++i) {
    const YAML::Node element = item.node[i];
    const YAML::Mark mark = element.Mark().is_null() ? item.mark : element.Mark();
    elements.push_back(Item{element, mark, fmt::format("{}[{}]", item.path, i)});
  }
  return elements;
}

// A list of text values; elements that are not text are reported and left out.
std::optional<std::vector<std::pair<std::string, Item>>> read_string_list(const Item& item, const std::string& expected,
                                                                          Problems& problems) {
  const auto elements = read_list(item, expected, problems);
  if (!elements) return std::nullopt;
  std::vector<std::pair<std::string, Item>> strings;
  for (const auto& e : *elements)
    if (auto s = read_string(e, "text (an element of " + expected + ")", problems)) strings.emplace_back(*s, e);
  return strings;
}

// Participant and field names end up in messages, environment variables,
// socket names and trace group names: keep them to a portable alphabet.
bool is_valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

void check_choice(const Item& item, const std::string& value, const std::vector<std::string>& choices,
                  const std::string& kind, Problems& problems) {
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return;
  problems.add(item.mark, item.path, fmt::format("'{}' is not a known {}", value, kind),
               fmt::format("{}expected one of: {}", did_you_mean(value, choices), fmt::join(choices, ", ")));
}

// ---------------------------------------------------------------------------
// ${name} substitution and paths

bool is_variable_name(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Replaces each ${name} by its value from `vars`, else from the environment.
// Reports unknown names; a '$' not followed by '{' is kept as it is.
std::optional<std::string> substitute(const Item& item, const std::string& text, const Vars& vars, Problems& problems) {
  std::string result;
  bool ok = true;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t start = text.find("${", pos);
    if (start == std::string::npos) {
      result += text.substr(pos);
      break;
    }
    result += text.substr(pos, start - pos);
    const std::size_t close = text.find('}', start + 2);
    if (close == std::string::npos) {
      problems.add(item.mark, item.path, fmt::format("'${{' without closing '}}' in '{}'", text),
                   "write variables as ${name}");
      return std::nullopt;
    }
    const std::string name = text.substr(start + 2, close - start - 2);
    pos = close + 1;
    if (!is_variable_name(name)) {
      problems.add(item.mark, item.path, fmt::format("'${{{}}}' is not a variable name", name),
                   "variable names are letters, digits and '_', not starting with a digit");
      ok = false;
      continue;
    }
    const auto var = std::find_if(vars.begin(), vars.end(), [&](const auto& v) { return v.first == name; });
    if (var != vars.end()) {
      result += var->second;
    } else if (const char* env = std::getenv(name.c_str())) {
      result += env;
    } else {
      std::vector<std::string> known;
      for (const auto& v : vars) known.push_back(v.first);
      problems.add(item.mark, item.path, fmt::format("unknown variable '${{{}}}'", name),
                   fmt::format("{}set the environment variable {} or correct the name (variables given by pfc: {})",
                               did_you_mean(name, known), name,
                               known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return result;
}

fs::path absolute_in(const fs::path& case_dir, const std::string& path) {
  const fs::path p(path);
  return (p.is_absolute() ? p : case_dir / p).lexically_normal();
}

// "'${pfc_bin}/x' (= '/abs/x')" when substitution changed the text, else "'/abs/x'".
std::string shown(const std::string& written, const std::string& resolved) {
  return written == resolved ? fmt::format("'{}'", resolved) : fmt::format("'{}' (= '{}')", written, resolved);
}

// The first executable file called `name` in the folders of PATH.
std::optional<fs::path> find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::stringstream folders(path);
  std::string folder;
  while (std::getline(folders, folder, ':')) {
    if (folder.empty()) continue;  // the current folder: never implicitly, it changes between runs
    const fs::path candidate = fs::absolute(fs::path(folder) / name).lexically_normal();
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

// The absolute path of a participant's program. A name with a '/' is a path
// (relative to the case folder); a bare name is looked up in PATH, as a shell would.
std::optional<std::string> resolve_executable(const Item& item, const std::string& written, const std::string& expanded,
                                              const fs::path& case_dir, Problems& problems) {
  if (expanded.find('/') == std::string::npos) {
    if (auto found = find_in_path(expanded)) return found->string();
    problems.add(item.mark, item.path, fmt::format("{} is not found in PATH", shown(written, expanded)),
                 "give the program's path (relative to the case folder or absolute) or add its folder to PATH");
    return std::nullopt;
  }
  const fs::path path = absolute_in(case_dir, expanded);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    problems.add(item.mark, item.path, fmt::format("{} does not exist", shown(written, path.string())),
                 fmt::format("build or install the program, or correct the path (relative paths start at the case "
                             "folder {})",
                             case_dir.string()));
    return std::nullopt;
  }
  if (!fs::is_regular_file(path, ec)) {
    problems.add(item.mark, item.path, fmt::format("{} is not a file", shown(written, path.string())),
                 "give the path of the program itself");
    return std::nullopt;
  }
  if (::access(path.c_str(), X_OK) != 0) {
    problems.add(item.mark, item.path, fmt::format("{} is not executable", shown(written, path.string())),
                 "make it executable (chmod +x) or give the right program");
    return std::nullopt;
  }
  return path.string();
}

// ---------------------------------------------------------------------------
// Integer ratios: substeps per window, windows per run

bool is_whole(double ratio) { return std::abs(ratio - std::round(ratio)) <= kRatioTolerance * ratio; }

void check_dt(const Item& item, double dt, double window, ParticipantConfig& participant, Problems& problems) {
  const double ratio = window / dt;
  if (ratio >= 0.5 && is_whole(ratio)) {
    if (std::round(ratio) > INT_MAX) {
      problems.add(item.mark, item.path, fmt::format("window/dt = {:.12g} substeps per window is too many", ratio),
                   fmt::format("use a dt larger than {:.12g} s", window / INT_MAX));
      return;
    }
    participant.substeps = static_cast<int>(std::round(ratio));
    return;
  }
  if (ratio < 1) {
    problems.add(item.mark, item.path,
                 fmt::format("dt = {} s is longer than the window {} s (window/dt = {:.12g})", dt, window, ratio),
                 fmt::format("a participant takes a whole number of steps per window: use dt = window/N, e.g. "
                             "{:.12g} (N=1), or lengthen time.window",
                             window));
    return;
  }
  const double lower = std::floor(ratio), upper = std::ceil(ratio);
  problems.add(item.mark, item.path,
               fmt::format("dt = {} s does not divide the window {} s (window/dt = {:.12g})", dt, window, ratio),
               fmt::format("a participant takes a whole number of steps per window: use dt = window/N, e.g. "
                           "{:.12g} (N={}) or {:.12g} (N={})",
                           window / lower, lower, window / upper, upper));
}

void check_end(const Item& item, double end, double window, CaseConfig& config, Problems& problems) {
  const double ratio = end / window;
  if (ratio >= 0.5 && is_whole(ratio)) {
    config.num_windows = static_cast<std::int64_t>(std::llround(ratio));
    return;
  }
  if (ratio < 1) {
    problems.add(
        item.mark, item.path,
        fmt::format("end = {} s is shorter than one window of {} s (end/window = {:.12g})", end, window, ratio),
        fmt::format("a run is a whole number of windows: use end = N * window, e.g. {:.12g} (N=1)", window));
    return;
  }
  const double lower = std::floor(ratio), upper = std::ceil(ratio);
  problems.add(
      item.mark, item.path,
      fmt::format("end = {} s is not a whole number of windows of {} s (end/window = {:.12g})", end, window, ratio),
      fmt::format("a run is a whole number of windows: use end = N * window, e.g. {:.12g} (N={}) or "
                  "{:.12g} (N={})",
                  lower * window, lower, upper * window, upper));
}

// ---------------------------------------------------------------------------
// Sections

struct Context {
  fs::path case_dir;
  const Vars& vars;
  Problems& problems;
};

// Where each participant's values were written, for the checks across participants.
struct ParticipantSource {
  Item item;
  std::optional<Item> name;
  std::vector<std::pair<std::string, Item>> offers;
  std::vector<std::pair<std::string, Item>> needs;
};

void read_time(const MapView& root, CaseConfig& config, std::optional<Item>& end_item, Context& ctx) {
  const auto time = root.require("time",
                                 "add a time section: time: {window: <coupling window [s]>, end: <end "
                                 "time [s]>}");
  if (!time) return;
  const MapView map(*time, {"window", "end"}, "a mapping with keys window and end", ctx.problems);
  if (const auto window = map.require("window", "add the coupling window length in seconds, e.g. window: 1.0e-3"))
    if (auto v = read_positive_number(*window, "the coupling window in seconds, > 0, e.g. 1.0e-3", ctx.problems))
      config.window = *v;
  end_item = map.require("end", "add the end time in seconds, a whole number of windows, e.g. end: 0.1");
  if (end_item)
    if (auto v = read_positive_number(*end_item, "the end time in seconds, > 0, e.g. 0.1", ctx.problems))
      config.end_time = *v;
}

// A transport's own keys of the transport mapping, for its read_settings():
// values are read and reported as everywhere else in the file.
class TransportKeys final : public transport::TransportSection {
 public:
  TransportKeys(const MapView* map, Problems& problems) : map_(map), problems_(problems) {}

  std::optional<std::string> text(const std::string& key, const std::string& expected) override {
    const auto item = get(key);
    return item ? read_nonempty_string(*item, expected, problems_) : std::nullopt;
  }
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& choices,
                                    const std::string& what) override {
    const auto item = get(key);
    if (!item) return std::nullopt;
    auto value = read_string(*item, fmt::format("one of: {}", fmt::join(choices, ", ")), problems_);
    if (!value) return std::nullopt;
    check_choice(*item, *value, choices, what, problems_);
    if (std::find(choices.begin(), choices.end(), *value) == choices.end()) return std::nullopt;
    return value;
  }
  std::optional<long long> integer(const std::string& key, long long min, long long max,
                                   const std::string& expected) override {
    const auto item = get(key);
    return item ? read_integer(*item, min, max, expected, problems_) : std::nullopt;
  }
  std::optional<std::vector<std::string>> text_list(const std::string& key, const std::string& expected) override {
    const auto item = get(key);
    if (!item) return std::nullopt;
    const auto list = read_string_list(*item, expected, problems_);
    if (!list) return std::nullopt;
    std::vector<std::string> values;
    for (const auto& [value, _] : *list) values.push_back(value);
    return values;
  }

 private:
  std::optional<Item> get(const std::string& key) const { return map_ ? map_->get(key) : std::nullopt; }
  const MapView* map_;  // null: the file has no transport mapping
  Problems& problems_;
};

// The keys every transport has are read here; each registered transport reads
// and checks its own keys (so a mistake in them is reported whichever transport
// is selected), and the selected one's settings are kept.
void read_transport(const MapView& root, TransportConfig& transport, Context& ctx) {
  std::vector<std::string> keys{"type", "timeout", "connect_timeout"};
  std::string expected = "a mapping with keys type, timeout, connect_timeout";
  const auto names = transport::transport_names();
  for (const auto& name : names) {
    const auto& factory = transport::find_transport(name);
    if (factory.keys.empty()) continue;
    keys.insert(keys.end(), factory.keys.begin(), factory.keys.end());
    expected += fmt::format(", {} ({})", fmt::join(factory.keys, ", "), name);
  }
  std::optional<MapView> map;
  if (const auto item = root.get("transport")) map.emplace(*item, keys, expected, ctx.problems);
  if (map) {
    if (const auto type = map->get("type"))
      if (auto v = read_string(*type, fmt::format("a transport name: {}", fmt::join(names, ", ")), ctx.problems)) {
        check_choice(*type, *v, names, "transport", ctx.problems);
        transport.type = *v;
      }
    if (const auto timeout = map->get("timeout"))
      if (auto v = read_positive_number(*timeout, "the longest silence of a participant in seconds, > 0, e.g. 30",
                                        ctx.problems))
        transport.timeout = *v;
    if (const auto timeout = map->get("connect_timeout"))
      if (auto v = read_positive_number(*timeout, "the longest wait for all participants in seconds, > 0, e.g. 60",
                                        ctx.problems))
        transport.connect_timeout = *v;
  }
  for (const auto& name : names) {
    const auto& factory = transport::find_transport(name);
    if (!factory.read_settings) continue;
    TransportKeys section(map ? &*map : nullptr, ctx.problems);
    auto settings = factory.read_settings(section);
    if (name == transport.type) transport.settings = std::move(settings);
  }
}

// Reads scheme.type; returns the scheme.order list, checked later against the participants.
std::optional<std::vector<std::pair<std::string, Item>>> read_scheme(const MapView& root, SchemeConfig& scheme,
                                                                     std::optional<Item>& order_item, Context& ctx) {
  const auto item = root.get("scheme");
  if (!item) return std::nullopt;
  const MapView map(*item, {"type", "order"}, "a mapping with keys type and order", ctx.problems);
  if (const auto type = map.get("type"))
    if (auto v = read_string(*type, fmt::format("a coupling scheme: {}", fmt::join(kSchemes, ", ")), ctx.problems)) {
      check_choice(*type, *v, kSchemes, "coupling scheme", ctx.problems);
      scheme.type = *v;
    }
  order_item = map.get("order");
  if (!order_item) return std::nullopt;
  return read_string_list(*order_item, "the participant names in execution order, e.g. [dem, body, fluid]",
                          ctx.problems);
}

void read_trace(const MapView& root, TraceConfig& trace, Context& ctx) {
  trace.file = (ctx.case_dir / "trace.h5").string();
  const auto item = root.get("trace");
  if (!item) return;
  const MapView map(*item, {"enabled", "file"}, "a mapping with keys enabled and file", ctx.problems);
  if (const auto enabled = map.get("enabled"))
    if (auto v = read_bool(*enabled, ctx.problems)) trace.enabled = *v;
  const auto file = map.get("file");
  if (!file) return;
  const auto written = read_nonempty_string(*file, "the trace file path, e.g. trace.h5", ctx.problems);
  if (!written) return;
  const auto expanded = substitute(*file, *written, ctx.vars, ctx.problems);
  if (!expanded) return;
  const fs::path path = absolute_in(ctx.case_dir, *expanded);
  trace.file = path.string();
  // Only when tracing: a missing folder would otherwise fail at the first write, mid-run.
  std::error_code ec;
  if (trace.enabled && !fs::is_directory(path.parent_path(), ec))
    ctx.problems.add(file->mark, file->path,
                     fmt::format("the folder of {} does not exist", shown(*written, path.string())),
                     "create it or correct the path (relative paths start at the case folder)");
}

void read_participant(const Item& item, ParticipantConfig& p, ParticipantSource& source, const CaseConfig& config,
                      Context& ctx) {
  const MapView map(
      item, {"name", "role", "executable", "args", "working_directory", "dt", "offers", "needs", "setup", "env"},
      "a participant: a mapping with keys name, role, executable, dt, and optionally args, "
      "working_directory, offers, needs, setup, env",
      ctx.problems);
  source.item = item;
  if (!map.valid()) return;

  if ((source.name = map.require("name", "add the participant's name, e.g. name: fluid")))
    if (auto v = read_nonempty_string(*source.name, "a participant name, e.g. fluid", ctx.problems)) {
      if (is_valid_name(*v))
        p.name = *v;
      else
        ctx.problems.add(source.name->mark, source.name->path, fmt::format("'{}' is not a valid name", *v),
                         "use letters, digits, '_' and '-' only");
    }
  if (const auto role =
          map.require("role", fmt::format("add the participant's role: role: {}", fmt::join(kRoles, " | "))))
    if (auto v = read_string(*role, fmt::format("a role: {}", fmt::join(kRoles, ", ")), ctx.problems)) {
      check_choice(*role, *v, kRoles, "role", ctx.problems);
      p.role = *v;
    }
  if (const auto exe = map.require("executable", "add the program to run, e.g. executable: ${pfc_bin}/pfc-dummy"))
    if (auto written = read_nonempty_string(*exe, "the program to run, e.g. ${pfc_bin}/pfc-dummy", ctx.problems))
      if (auto expanded = substitute(*exe, *written, ctx.vars, ctx.problems))
        if (auto path = resolve_executable(*exe, *written, *expanded, ctx.case_dir, ctx.problems)) p.executable = *path;
  if (const auto args = map.get("args"))
    if (auto list = read_string_list(*args, "a list of arguments, e.g. [--elements, \"100000\"]", ctx.problems))
      for (const auto& [arg, arg_item] : *list)
        if (auto expanded = substitute(arg_item, arg, ctx.vars, ctx.problems)) p.args.push_back(*expanded);

  if (const auto setup = map.get("setup"))
    if (auto list = read_string_list(*setup, "a list of shell commands, e.g. [blockMesh]", ctx.problems))
      for (const auto& [cmd, cmd_item] : *list)
        if (auto expanded = substitute(cmd_item, cmd, ctx.vars, ctx.problems)) p.setup.push_back(*expanded);
  if (const auto env = map.get("env"))
    if (auto list = read_string_list(*env, "a list of NAME=value strings, e.g. [\"OMP_NUM_THREADS=1\"]", ctx.problems))
      for (const auto& [entry, entry_item] : *list) {
        const auto eq = entry.find('=');
        if (eq == std::string::npos || eq == 0) {
          ctx.problems.add(entry_item.mark, entry_item.path, fmt::format("'{}' is not NAME=value", entry),
                           "write each variable as NAME=value");
          continue;
        }
        if (auto expanded = substitute(entry_item, entry.substr(eq + 1), ctx.vars, ctx.problems))
          p.env.emplace_back(entry.substr(0, eq), *expanded);
      }

  p.working_directory = ctx.case_dir.string();
  if (const auto wd = map.get("working_directory"))
    if (auto written = read_nonempty_string(*wd, "a folder, relative to the case folder or absolute", ctx.problems))
      if (auto expanded = substitute(*wd, *written, ctx.vars, ctx.problems)) {
        const fs::path path = absolute_in(ctx.case_dir, *expanded);
        std::error_code ec;
        if (fs::is_directory(path, ec))
          p.working_directory = path.string();
        else
          ctx.problems.add(wd->mark, wd->path,
                           fmt::format("{} is not an existing folder", shown(*written, path.string())),
                           "create it or correct the path (relative paths start at the case folder)");
      }

  if (const auto dt = map.require("dt", "add the participant's time step in seconds, e.g. dt: 1.0e-4"))
    if (auto v = read_positive_number(*dt, "the participant's time step in seconds, > 0, e.g. 1.0e-4", ctx.problems)) {
      p.dt = *v;
      if (config.window > 0) check_dt(*dt, *v, config.window, p, ctx.problems);
    }

  if (const auto offers = map.get("offers"))
    if (auto list = read_string_list(*offers, "a list of field names, e.g. [particle_forces]", ctx.problems))
      source.offers = std::move(*list);
  if (const auto needs = map.get("needs"))
    if (auto list = read_string_list(*needs, "a list of field names, e.g. [particle_state]", ctx.problems))
      source.needs = std::move(*list);
}

// A field's name in messages about participant i.
std::string participant_label(const CaseConfig& config, std::size_t i) {
  const auto& name = config.participants[i].name;
  return name.empty() ? fmt::format("participants[{}]", i) : fmt::format("'{}'", name);
}

void check_unique_names(const CaseConfig& config, const std::vector<ParticipantSource>& sources, Problems& problems) {
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < config.participants.size(); ++i) {
    const auto& name = config.participants[i].name;
    if (name.empty()) continue;
    const auto [it, inserted] = first.emplace(name, i);
    if (!inserted)
      problems.add(sources[i].name->mark, sources[i].name->path,
                   fmt::format("participant name '{}' is already used by participants[{}]", name, it->second),
                   "give every participant a different name");
  }
}

// Fields: one per name offered, in order of first offer; its producer and consumers.
void derive_fields(CaseConfig& config, const std::vector<ParticipantSource>& sources, Problems& problems) {
  struct Offer {
    std::size_t producer;  // participant index
    std::string where;     // key path of the offer, for messages
    std::size_t field;     // index in config.fields
  };
  std::map<std::string, Offer> offered;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    std::set<std::string> own;
    for (const auto& [field, item] : sources[i].offers) {
      if (!is_valid_name(field)) {
        problems.add(item.mark, item.path, fmt::format("'{}' is not a valid field name", field),
                     "use letters, digits, '_' and '-' only");
        continue;
      }
      if (!own.insert(field).second) {
        problems.add(item.mark, item.path, fmt::format("field '{}' is listed twice", field), "list it once");
        continue;
      }
      const auto [it, inserted] = offered.emplace(field, Offer{i, item.path, config.fields.size()});
      if (!inserted) {
        problems.add(item.mark, item.path,
                     fmt::format("field '{}' is already offered by participant {} ({})", field,
                                 participant_label(config, it->second.producer), it->second.where),
                     "a field has exactly one producer: remove it from one of the two offers lists");
        continue;
      }
      FieldConfig f;
      f.name = field;
      f.id = static_cast<std::uint32_t>(config.fields.size());
      f.producer = config.participants[i].name;
      config.fields.push_back(f);
      config.participants[i].offers.push_back(field);
    }
  }

  std::vector<std::string> offered_names;
  for (const auto& f : config.fields) offered_names.push_back(f.name);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    std::set<std::string> own;
    for (const auto& [field, item] : sources[i].needs) {
      if (!own.insert(field).second) {
        problems.add(item.mark, item.path, fmt::format("field '{}' is listed twice", field), "list it once");
        continue;
      }
      const auto it = offered.find(field);
      if (it == offered.end()) {
        problems.add(item.mark, item.path,
                     fmt::format("participant {} needs field '{}' that no participant offers",
                                 participant_label(config, i), field),
                     fmt::format("{}add it to the offers of the participant that computes it (offered fields: {})",
                                 did_you_mean(field, offered_names),
                                 offered_names.empty() ? "none" : fmt::format("{}", fmt::join(offered_names, ", "))));
        continue;
      }
      if (it->second.producer == i) {
        problems.add(
            item.mark, item.path,
            fmt::format("participant {} needs field '{}' that it offers itself", participant_label(config, i), field),
            "fields go from one participant to others: remove it from needs");
        continue;
      }
      config.fields[it->second.field].consumers.push_back(config.participants[i].name);
      config.participants[i].needs.push_back(field);
    }
  }
}

// scheme.order: every participant exactly once; default the file order.
void check_order(CaseConfig& config, const std::optional<std::vector<std::pair<std::string, Item>>>& order,
                 const std::optional<Item>& order_item, Problems& problems) {
  std::vector<std::string> names;
  for (const auto& p : config.participants)
    if (!p.name.empty()) names.push_back(p.name);
  if (!order) {
    if (!order_item) config.scheme.order = names;  // absent: file order
    return;
  }
  std::set<std::string> seen;
  for (const auto& [name, item] : *order) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      problems.add(item.mark, item.path, fmt::format("'{}' is not a participant", name),
                   fmt::format("{}participants: {}", did_you_mean(name, names), fmt::join(names, ", ")));
    } else if (!seen.insert(name).second) {
      problems.add(item.mark, item.path, fmt::format("participant '{}' is listed twice", name), "list it once");
    } else {
      config.scheme.order.push_back(name);
    }
  }
  std::vector<std::string> missing;
  for (const auto& name : names)
    if (!seen.count(name)) missing.push_back(name);
  if (!missing.empty())
    problems.add(order_item->mark, order_item->path,
                 fmt::format("participant{} {} {} missing", missing.size() > 1 ? "s" : "", quoted_list(missing),
                             missing.size() > 1 ? "are" : "is"),
                 fmt::format("list every participant exactly once, e.g. order: [{}]", fmt::join(names, ", ")));
}

// ---------------------------------------------------------------------------
// The file itself

std::string hash_bytes(const std::string& bytes) {
  return fmt::format("{:016x}", static_cast<unsigned long long>(XXH3_64bits(bytes.data(), bytes.size())));
}

// The file's bytes, or a UserError naming it.
std::string read_bytes(const std::string& path, const char* what) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw UserError(
        fmt::format("{}: the {} does not exist; check the path (relative paths start at the current "
                    "folder {})",
                    path, what, fs::current_path(ec).string()));
  if (fs::is_directory(path, ec))
    throw UserError(fmt::format("{}: is a folder, not a {}; give the file itself, e.g. {}", path, what,
                                (fs::path(path) / "case.yaml").lexically_normal().string()));
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in.good() && !in.eof())
    throw UserError(fmt::format("{}: cannot read the {}; check its permissions", path, what));
  return bytes.str();
}

// Counts the YAML documents of `bytes` by their '---' separators: yaml-cpp 0.7's
// LoadAll never returns on some malformed input (e.g. `"a",`, found by
// fuzz_case_config), so the file is parsed once with Load and the separators are
// counted on the text.
std::size_t document_separators_after_content(const std::string& bytes) {
  std::istringstream in(bytes);
  std::string line;
  bool content = false;
  std::size_t separators = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool separator = line == "---" || line.rfind("--- ", 0) == 0;
    if (separator && content) ++separators;
    const auto first = line.find_first_not_of(" \t");
    if (!separator && first != std::string::npos && line[first] != '#' && line[first] != '%') content = true;
  }
  return separators;
}

YAML::Node parse(const std::string& bytes, const std::string& path) {
  YAML::Node document;
  try {
    document = YAML::Load(bytes);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line;
    const int column = e.mark.is_null() ? 0 : e.mark.column;
    throw UserError(
        fmt::format("{}:{}:{}: YAML syntax: {}; fix the syntax here (indentation, ':' after keys, "
                    "matching quotes and brackets)",
                    path, line + 1, column + 1, e.msg));
  }
  if (const std::size_t more = document_separators_after_content(bytes); more > 0)
    throw UserError(
        fmt::format("{}:1:1: (top level): the file holds {} YAML documents; a case file is one "
                    "document: remove the '---' separators",
                    path, more + 1));
  if (!document || document.IsNull())
    throw UserError(
        fmt::format("{}:1:1: (top level): the file is empty; write a case: pfc_case: 1, time, "
                    "participants (see docs/case-file.md)",
                    path));
  return document;
}

}  // namespace

std::string hash_file(const std::string& path) { return hash_bytes(read_bytes(path, "file")); }

CaseConfig load_case(const std::string& path, const Vars& vars) {
  CaseConfig config;
  const fs::path absolute = fs::absolute(path).lexically_normal();
  config.path = absolute.string();
  config.directory = absolute.parent_path().string();
  // Hash the bytes that are parsed, so the hash names exactly this case.
  const std::string bytes = read_bytes(config.path, "case file");
  config.hash = hash_bytes(bytes);
  const YAML::Node root = parse(bytes, config.path);

  Problems problems(config.path);
  Context ctx{absolute.parent_path(), vars, problems};
  const MapView map(Item{root, root.Mark(), ""},
                    {"pfc_case", "name", "time", "transport", "scheme", "trace", "participants"},
                    "a mapping with keys pfc_case, name, time, transport, scheme, trace, participants", problems);
  if (!map.valid()) problems.throw_if_any();

  if (const auto version = map.require("pfc_case", "add the format version as the first line: pfc_case: 1"))
    if (auto v = read_integer(*version, LLONG_MIN, LLONG_MAX, "the format version 1", problems);
        v && *v != kFormatVersion)
      problems.add(version->mark, version->path, fmt::format("format version {} is not supported", *v),
                   fmt::format("this pfc reads version {}: write pfc_case: {} (see docs/case-file.md)", kFormatVersion,
                               kFormatVersion));

  config.name = absolute.parent_path().filename().string();
  if (const auto name = map.get("name"))
    if (auto v = read_nonempty_string(*name, "the case name, e.g. dummy_exchange", problems)) config.name = *v;

  std::optional<Item> end_item;
  read_time(map, config, end_item, ctx);
  if (end_item && config.window > 0 && config.end_time > 0)
    check_end(*end_item, config.end_time, config.window, config, problems);
  read_transport(map, config.transport, ctx);
  std::optional<Item> order_item;
  const auto order = read_scheme(map, config.scheme, order_item, ctx);
  read_trace(map, config.trace, ctx);

  std::vector<ParticipantSource> sources;
  if (const auto participants = map.require("participants",
                                            "add the list of participants: participants: [{name: "
                                            "..., role: ..., executable: ..., dt: ...}, ...]"))
    if (auto list = read_list(*participants, "a list of participants", problems)) {
      if (list->empty())
        problems.add(participants->mark, participants->path, "the list is empty", "add at least one participant");
      config.participants.resize(list->size());
      sources.resize(list->size());
      for (std::size_t i = 0; i < list->size(); ++i)
        read_participant((*list)[i], config.participants[i], sources[i], config, ctx);
    }
  check_unique_names(config, sources, problems);
  derive_fields(config, sources, problems);
  check_order(config, order, order_item, problems);

  problems.throw_if_any();
  return config;
}

const ParticipantConfig* CaseConfig::find_participant(const std::string& wanted) const {
  const int i = participant_index(wanted);
  return i < 0 ? nullptr : &participants[static_cast<std::size_t>(i)];
}

int CaseConfig::participant_index(const std::string& wanted) const {
  for (std::size_t i = 0; i < participants.size(); ++i)
    if (participants[i].name == wanted) return static_cast<int>(i);
  return -1;
}

const FieldConfig* CaseConfig::find_field(const std::string& wanted) const {
  for (const auto& f : fields)
    if (f.name == wanted) return &f;
  return nullptr;
}

}  // namespace pfc
