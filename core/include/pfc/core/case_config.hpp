#pragma once
// The case file: what a coupled run is made of. Loaded and fully validated
// before anything starts (load_case). Every problem found is reported with the
// file, line, key and what is expected, all at once, in one UserError.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pfc {

struct ParticipantConfig {
  std::string name;                 // unique, [A-Za-z0-9_-]+
  std::string role;                 // "fluid" | "dem" | "body"
  std::string executable;           // absolute path after ${var} expansion
  std::vector<std::string> args;    // after ${var} expansion
  std::string working_directory;    // absolute; default: the case directory
  double dt = 0;                    // the participant's own time step [s]
  int substeps = 1;                 // window / dt, an integer (checked)
  std::vector<std::string> offers;  // fields it writes
  std::vector<std::string> needs;   // fields it reads
  std::vector<std::string> setup;   // shell commands run in working_directory before it starts (e.g. blockMesh)
  std::vector<std::pair<std::string, std::string>> env;  // extra environment variables
};

namespace transport {
struct TransportSettings;
}

struct TransportConfig {
  std::string type = "zmq";     // transport registry name (pfc/transport/transport_registry.hpp)
  double timeout = 30;          // [s] longest silence of a connected participant
  double connect_timeout = 60;  // [s] longest wait for every participant to say hello
  // The selected transport's own keys, read and checked by it
  // (pfc/transport/transport_section.hpp); null: its defaults.
  std::shared_ptr<const transport::TransportSettings> settings;
};

struct SchemeConfig {
  std::string type = "serial_staggered";  // registry name of the coupling scheme
  std::vector<std::string> order;         // participant names, in execution order within a window
};

struct TraceConfig {
  bool enabled = false;
  std::string file;  // absolute path; default <case dir>/trace.h5
};

struct FieldConfig {
  std::string name;
  std::uint32_t id = 0;                // index in CaseConfig::fields, carried in message headers
  std::string producer;                // the one participant that offers it
  std::vector<std::string> consumers;  // participants that need it
};

struct CaseConfig {
  std::string path;              // absolute path of the case file
  std::string directory;         // its folder
  std::string hash;              // 16 hex digits, XXH3-64 of the file's bytes
  std::string name;              // case name (default: folder name)
  double window = 0;             // coupling window length [s]
  double end_time = 0;           // [s]
  std::int64_t num_windows = 0;  // end_time / window, an integer (checked)
  TransportConfig transport;
  SchemeConfig scheme;
  TraceConfig trace;
  std::vector<ParticipantConfig> participants;
  std::vector<FieldConfig> fields;  // derived from offers/needs, in order of first offer

  const ParticipantConfig* find_participant(const std::string& name) const;
  int participant_index(const std::string& name) const;  // -1 when absent
  const FieldConfig* find_field(const std::string& name) const;
};

// Reads and validates a case file. Throws pfc::UserError listing every problem.
// `vars` are extra ${name} substitutions (for example pfc_bin) in executable, args
// and paths; environment variables are substituted too.
CaseConfig load_case(const std::string& path, const std::vector<std::pair<std::string, std::string>>& vars = {});

// XXH3-64 of a file's bytes as 16 hex digits; the handshake compares it.
std::string hash_file(const std::string& path);

}  // namespace pfc
