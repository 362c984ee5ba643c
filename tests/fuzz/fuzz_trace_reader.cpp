// libFuzzer target: the trace reader (coupler/trace/trace_reader.cpp) on what
// it decodes from a trace: the root attributes (format, case, window,
// participants, fields), the rows of /messages and the extent of /payload.
// Each input is written as an HDF5 file in the trace layout (trace_layout.hpp)
// with the input's values, then read back: open, every header and payload,
// the summary. HDF5's own parsing of the file's bytes is not fuzzed: it is not
// pfc's code and is not built with the sanitizers.
//
// Input: [variant: u8][text length: u16 LE][text][payload extent: u16 LE][rows],
// text = lines: format (variant bit 0 clear: the real one), case name, case
// hash, case text, participants (comma-separated), fields (comma-separated);
// rows = 104-byte Row records (at most 64). Variant bits: 1 fixed-length
// strings, 2 window stored as text, 3 no /payload, 4 no participants attribute.
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pfc/core/user_error.hpp"
#include "pfc/trace/trace_reader.hpp"
#include "trace_layout.hpp"

namespace {
namespace detail = pfc::trace::detail;
using detail::Handle;

const std::string& trace_path() {
  static const std::string path = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/pfc-fuzz-trace-XXXXXX";
    if (::mkdtemp(dir.data()) == nullptr) std::abort();
    static std::string made = dir;
    std::atexit([] {
      std::remove((made + "/trace.h5").c_str());
      ::rmdir(made.c_str());
    });
    return dir + "/trace.h5";
  }();
  return path;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return parts;
    begin = end + 1;
  }
}

void write_strings(hid_t file, const char* name, const std::vector<std::string>& values, bool fixed) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  std::size_t longest = 1;
  for (const auto& v : values) longest = std::max(longest, v.size());
  H5Tset_size(type.get(), fixed ? longest : H5T_VARIABLE);
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle attr(H5Acreate2(file, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) std::abort();
  if (n == 0) return;
  if (fixed) {
    std::vector<char> buffer(longest * values.size(), '\0');
    for (std::size_t i = 0; i < values.size(); ++i)
      std::memcpy(buffer.data() + i * longest, values[i].data(), values[i].size());
    H5Awrite(attr.get(), type.get(), buffer.data());
  } else {
    std::vector<const char*> texts;
    for (const auto& v : values) texts.push_back(v.c_str());
    H5Awrite(attr.get(), type.get(), texts.data());
  }
}

void write_dataset(hid_t file, const char* name, hid_t type, hsize_t n, const void* values) {
  const hsize_t unlimited = H5S_UNLIMITED, chunk = 64;
  Handle space(H5Screate_simple(1, &n, &unlimited), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), 1, &chunk);
  Handle dataset(H5Dcreate2(file, name, type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) std::abort();
  if (n > 0 && values != nullptr) H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  static const bool quiet = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)quiet;
  const std::uint8_t variant = data[0];
  const std::size_t text_length = std::min<std::size_t>(data[1] | (std::size_t{data[2]} << 8), size - 3);
  const std::vector<std::string> lines = split(std::string(reinterpret_cast<const char*>(data) + 3, text_length), '\n');
  std::size_t at = 3 + text_length;
  std::size_t payload_extent = 0;
  if (at + 2 <= size) {
    payload_extent = data[at] | (std::size_t{data[at + 1]} << 8);
    at += 2;
  }
  const std::size_t n_rows = std::min<std::size_t>((size - at) / sizeof(detail::Row), 64);
  std::vector<detail::Row> rows(n_rows);
  if (n_rows > 0) std::memcpy(rows.data(), data + at, n_rows * sizeof(detail::Row));
  const auto line = [&](std::size_t i) { return i < lines.size() ? lines[i] : std::string(); };
  const bool fixed = variant & 2;

  const std::string& path = trace_path();
  {
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) std::abort();
    write_strings(file.get(), detail::kAttrFormat, {(variant & 1) ? line(0) : std::string(detail::kFormat)}, fixed);
    write_strings(file.get(), detail::kAttrCaseName, {line(1)}, fixed);
    write_strings(file.get(), detail::kAttrCaseHash, {line(2)}, fixed);
    write_strings(file.get(), detail::kAttrCaseText, {line(3)}, fixed);
    if (variant & 4) {
      write_strings(file.get(), detail::kAttrWindow, {"0.001"}, fixed);
    } else {
      const double window = 1e-3;
      Handle space(H5Screate(H5S_SCALAR), H5Sclose);
      Handle attr(H5Acreate2(file.get(), detail::kAttrWindow, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                  H5Aclose);
      H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &window);
    }
    if (!(variant & 16)) write_strings(file.get(), detail::kAttrParticipants, split(line(4), ','), fixed);
    write_strings(file.get(), detail::kAttrFields, split(line(5), ','), fixed);
    Handle row_file_type = detail::make_row_type(true), row_memory_type = detail::make_row_type(false);
    write_dataset(file.get(), detail::kMessages, row_file_type.get(), n_rows, nullptr);
    if (n_rows > 0) {
      Handle messages(H5Dopen2(file.get(), detail::kMessages, H5P_DEFAULT), H5Dclose);
      H5Dwrite(messages.get(), row_memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data());
    }
    if (!(variant & 8)) {
      std::vector<std::uint8_t> payload(payload_extent);
      for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 31 + 7);
      write_dataset(file.get(), detail::kPayload, H5T_STD_U8LE, payload_extent, payload.data());
    }
  }
  try {
    const pfc::trace::TraceReader reader(path);
    for (std::size_t i = 0; i < reader.size(); ++i) {
      const auto& header = reader.header(i);
      if (reader.payload(i).size() != header.payload_bytes) std::abort();
    }
    (void)reader.summary();
  } catch (const pfc::UserError&) {
  }
  return 0;
}
