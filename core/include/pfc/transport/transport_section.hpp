#pragma once
// A transport's own keys in the case file's `transport` mapping. The case-file
// loader (core/src/case_config.cpp) reads the keys every transport has (type,
// timeout, connect_timeout) and hands the rest to each registered transport's
// read_settings() (transport_registry.hpp), which reads and checks its keys
// through a TransportSection: a value that is wrong is reported like every
// other problem of the case file, with the file, line, key and what is
// expected. The selected transport's settings are kept in
// TransportConfig::settings.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pfc/core/assert.hpp"
#include "pfc/core/case_config.hpp"

namespace pfc::transport {

// What a transport read from its keys; each transport derives its own.
struct TransportSettings {
  virtual ~TransportSettings() = default;
};

// Each reader returns the key's value when the key is given and the value is
// valid, nothing otherwise (a wrong value is reported; `expected` says, for the
// fix, what the key takes).
class TransportSection {
 public:
  virtual ~TransportSection() = default;
  virtual std::optional<std::string> text(const std::string& key, const std::string& expected) = 0;  // not empty
  // One of `choices`; `what` names them in the message ("zmq protocol").
  virtual std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& choices,
                                            const std::string& what) = 0;
  virtual std::optional<long long> integer(const std::string& key, long long min, long long max,
                                           const std::string& expected) = 0;
  virtual std::optional<std::vector<std::string>> text_list(const std::string& key, const std::string& expected) = 0;
};

// The settings of `config`'s transport as its type T; T's defaults when the
// configuration was built in code rather than read from a case file.
template <class T>
const T& settings_of(const TransportConfig& config) {
  static const T defaults{};
  if (!config.settings) return defaults;
  const auto* settings = dynamic_cast<const T*>(config.settings.get());
  PFC_ASSERT(settings != nullptr, "transport '{}': its settings are of another transport", config.type);
  return *settings;
}

}  // namespace pfc::transport
