#include "pfc/protocol/handshake.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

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

// An integer of type T, refused unless the JSON number is an integer in T's
// range: nlohmann's conversion of a float or of an out-of-range integer to a
// narrower type is undefined or wraps.
template <class T>
T integer(const json& v, const char* key, const char* what) {
  const auto refuse = [&] {
    return DecodeError(std::string(what) + " message: key '" + key + "' is " + v.dump() + ", not an integer in [" +
                       std::to_string(std::numeric_limits<T>::min()) + ", " +
                       std::to_string(std::numeric_limits<T>::max()) + "]");
  };
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) throw refuse();
    return static_cast<T>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if constexpr (std::is_unsigned_v<T>) {
      if (i < 0 || static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        throw refuse();
    } else {
      if (i < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          i > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        throw refuse();
    }
    return static_cast<T>(i);
  }
  throw refuse();
}

// A list of integers, whose elements get the same range check.
template <class T>
struct is_integer_list : std::false_type {};
template <class E>
struct is_integer_list<std::vector<E>> : std::bool_constant<std::is_integral_v<E> && !std::is_same_v<E, bool>> {};

template <class T>
T take(const json& j, const char* key, const char* what) {
  if (!j.is_object() || !j.contains(key)) throw DecodeError(std::string(what) + " message lacks the key '" + key + "'");
  const json& v = j.at(key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    return integer<T>(v, key, what);
  } else if constexpr (is_integer_list<T>::value) {
    if (!v.is_array()) throw DecodeError(std::string(what) + " message: key '" + key + "' is not an array");
    T out;
    for (const auto& e : v) out.push_back(integer<typename T::value_type>(e, key, what));
    return out;
  } else {
    try {
      return v.get<T>();
    } catch (const json::exception& e) {
      throw DecodeError(std::string(what) + " message: key '" + key + "' has the wrong type: " + e.what());
    }
  }
}
}  // namespace

std::string encode_hello(const Hello& h) {
  return json{{"name", h.name},     {"role", h.role},   {"protocol_version", h.protocol_version},
              {"offers", h.offers}, {"needs", h.needs}, {"case_hash", h.case_hash},
              {"pid", h.pid},       {"host", h.host},   {"data_endpoint", h.data_endpoint}}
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
  if (j.contains("data_endpoint")) h.data_endpoint = take<std::string>(j, "data_endpoint", "hello");
  return h;
}

std::string encode_welcome(const Welcome& w) {
  json fields = json::array();
  for (const auto& f : w.fields) fields.push_back({{"name", f.name}, {"id", f.id}});
  json peers = json::array(), inputs = json::array(), outputs = json::array();
  for (const auto& p : w.peers) peers.push_back({{"name", p.name}, {"data_endpoint", p.data_endpoint}});
  for (const auto& i : w.inputs) inputs.push_back({{"field", i.field}, {"from", i.from}, {"lag", i.lag}});
  for (const auto& o : w.outputs) outputs.push_back({{"field", o.field}, {"to", o.to}});
  return json{{"participant_index", w.participant_index},
              {"fields", fields},
              {"window", w.window},
              {"end_time", w.end_time},
              {"num_windows", w.num_windows},
              {"substeps", w.substeps},
              {"case_name", w.case_name},
              {"peers", peers},
              {"inputs", inputs},
              {"outputs", outputs},
              {"trace", w.trace}}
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
  if (j.contains("peers"))
    for (const auto& p : take<json>(j, "peers", "welcome"))
      w.peers.push_back(
          {take<std::string>(p, "name", "welcome peer"), take<std::string>(p, "data_endpoint", "welcome peer")});
  if (j.contains("inputs"))
    for (const auto& i : take<json>(j, "inputs", "welcome"))
      w.inputs.push_back({take<std::uint32_t>(i, "field", "welcome input"),
                          take<std::uint16_t>(i, "from", "welcome input"),
                          take<std::uint64_t>(i, "lag", "welcome input")});
  if (j.contains("outputs"))
    for (const auto& o : take<json>(j, "outputs", "welcome"))
      w.outputs.push_back({take<std::uint32_t>(o, "field", "welcome output"),
                           take<std::vector<std::uint16_t>>(o, "to", "welcome output")});
  if (j.contains("trace")) w.trace = take<bool>(j, "trace", "welcome");
  return w;
}

}  // namespace pfc::protocol
