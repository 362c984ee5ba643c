#include "pfc/protocol/handshake.hpp"

#include <nlohmann/json.hpp>

#include "pfc/protocol/codec.hpp"

namespace pfc::protocol {
namespace {
using nlohmann::json;

json parse(const std::string& text, const char* what) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw DecodeError(std::string(what) + " message is not valid JSON: " + e.what());
  }
}

template <class T>
T take(const json& j, const char* key, const char* what) {
  if (!j.is_object() || !j.contains(key))
    throw DecodeError(std::string(what) + " message lacks the key '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw DecodeError(std::string(what) + " message: key '" + key + "' has the wrong type: " + e.what());
  }
}
}  // namespace

std::string encode_hello(const Hello& h) {
  return json{{"name", h.name},         {"role", h.role},         {"protocol_version", h.protocol_version},
              {"offers", h.offers},     {"needs", h.needs},       {"case_hash", h.case_hash},
              {"pid", h.pid},           {"host", h.host}}
      .dump();
}

Hello decode_hello(const std::string& text) {
  const json j = parse(text, "hello");
  Hello h;
  h.name = take<std::string>(j, "name", "hello");
  h.role = take<std::string>(j, "role", "hello");
  h.protocol_version = take<std::uint16_t>(j, "protocol_version", "hello");
  h.offers = take<std::vector<std::string>>(j, "offers", "hello");
  h.needs = take<std::vector<std::string>>(j, "needs", "hello");
  h.case_hash = take<std::string>(j, "case_hash", "hello");
  h.pid = take<std::int64_t>(j, "pid", "hello");
  h.host = take<std::string>(j, "host", "hello");
  return h;
}

std::string encode_welcome(const Welcome& w) {
  json fields = json::array();
  for (const auto& f : w.fields) fields.push_back({{"name", f.name}, {"id", f.id}});
  return json{{"participant_index", w.participant_index}, {"fields", fields},
              {"window", w.window}, {"end_time", w.end_time}, {"num_windows", w.num_windows},
              {"substeps", w.substeps}, {"case_name", w.case_name}}
      .dump();
}

Welcome decode_welcome(const std::string& text) {
  const json j = parse(text, "welcome");
  Welcome w;
  w.participant_index = take<std::uint16_t>(j, "participant_index", "welcome");
  for (const auto& f : take<json>(j, "fields", "welcome"))
    w.fields.push_back({take<std::string>(f, "name", "welcome field"), take<std::uint32_t>(f, "id", "welcome field")});
  w.window = take<double>(j, "window", "welcome");
  w.end_time = take<double>(j, "end_time", "welcome");
  w.num_windows = take<std::uint64_t>(j, "num_windows", "welcome");
  w.substeps = take<int>(j, "substeps", "welcome");
  w.case_name = take<std::string>(j, "case_name", "welcome");
  return w;
}

}  // namespace pfc::protocol
