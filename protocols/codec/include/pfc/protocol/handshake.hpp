#pragma once
// Payloads of the hello and welcome messages (JSON text, element type u8).
// The coupler refuses a participant at connect, with a message saying what
// differs, when its protocol version, case hash, role, offers or needs do not
// match the case file.
#include <cstdint>
#include <string>
#include <vector>

namespace pfc::protocol {

struct Hello {
  std::string name;  // participant name as in the case file
  std::string role;  // fluid | dem | body
  std::uint16_t protocol_version = 0;
  std::vector<std::string> offers;  // fields it will write
  std::vector<std::string> needs;   // fields it will read
  std::string case_hash;            // hash of the case file it was started with
  std::int64_t pid = 0;
  std::string host;
  std::string data_endpoint;  // where its peers send it data ("" for MPI: ranks are known)
};

struct FieldId {
  std::string name;
  std::uint32_t id = 0;
};

// What a participant does in each window, derived by the coupler from the
// coupling scheme (the same for every window; in window k an input of lag L
// carries the value produced in window k - L, none when k - L < 0).
struct ScheduledInput {
  std::uint32_t field = 0;
  std::uint16_t from = 0;  // producer (participant index)
  std::uint64_t lag = 0;   // 0: produced earlier in the same window; 1: in the previous one
};
struct ScheduledOutput {
  std::uint32_t field = 0;
  std::vector<std::uint16_t> to;  // consumers (participant indices)
};
struct Peer {
  std::string name;
  std::string data_endpoint;
};

struct Welcome {
  std::uint16_t participant_index = 0;
  std::vector<FieldId> fields;  // every field of the case, with its id
  double window = 0;            // [s]
  double end_time = 0;          // [s]
  std::uint64_t num_windows = 0;
  int substeps = 1;  // the participant's own steps per window
  std::string case_name;
  // Direct data paths (docs/architecture.md): every participant by index, what
  // this one receives and sends in each window, and whether the coupler traces.
  std::vector<Peer> peers;
  std::vector<ScheduledInput> inputs;
  std::vector<ScheduledOutput> outputs;
  bool trace = false;
};

std::string encode_hello(const Hello& hello);
Hello decode_hello(const std::string& json);  // throws DecodeError naming the bad key
std::string encode_welcome(const Welcome& welcome);
Welcome decode_welcome(const std::string& json);

}  // namespace pfc::protocol
