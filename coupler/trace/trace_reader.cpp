// The trace reader. The layout is in trace_layout.hpp and docs/trace-format.md.
//
// A trace whose writer is still running, or was killed, is still marked "open
// for SWMR writing" in its superblock. HDF5 1.10 refuses a plain read-only open
// of such a file ("file is already open for write", the h5clear hint), but
// opens it with H5F_ACC_SWMR_READ, and then sees the state of the writer's
// last flush. So the reader opens with SWMR_READ first and falls back to a
// plain open for files that do not support SWMR (a trace rewritten by
// h5repack in an older format, for instance).
//
// Rows are read into memory once; payloads are read on demand.
#include "pfc/trace/trace_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "hdf5_handle.hpp"
#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "trace_layout.hpp"

namespace pfc::trace {
namespace {

using detail::Handle;
using detail::hdf5_error_text;
using detail::QuietErrors;
using detail::Row;

// "12.3 MB" (decimal units, like disk sizes), exact below 1 kB.
std::string human_bytes(std::uint64_t bytes) {
  if (bytes < 1000) return fmt::format("{} B", bytes);
  const char* units[] = {"kB", "MB", "GB", "TB", "PB"};
  double value = static_cast<double>(bytes) / 1000;
  int unit = 0;
  while (value >= 1000 && unit < 4) {
    value /= 1000;
    ++unit;
  }
  return fmt::format("{:.1f} {}", value, units[unit]);
}

}  // namespace

struct TraceReader::Impl {
  std::string path;
  Handle file, payload;
  TraceMetadata metadata;
  std::vector<protocol::Header> headers;
  std::vector<std::uint64_t> offsets;  // payload_offset of each message
  std::uint64_t payload_extent = 0;    // bytes in /payload
  std::uint64_t rows_in_file = 0;      // rows of /messages, including any a crash left unusable

  [[noreturn]] void damaged(const std::string& what) const {
    throw UserError("trace file '" + path + "' is damaged (" + what + "): " + hdf5_error_text() +
                    "; record the run again");
  }
  [[noreturn]] void not_a_trace(const std::string& what) const {
    throw UserError("'" + path + "' is not a pfc trace (" + what +
                    "); pass the trace file of a `pfc run` whose case has `trace: enabled: true`");
  }

  void open() {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw UserError("trace file '" + path + "' does not exist; check the path");
    if (std::filesystem::is_directory(path, ec))
      throw UserError("'" + path + "' is a directory, not a trace file; pass the .h5 file");
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    if (is_hdf5 < 0)
      throw UserError("cannot read '" + path + "': " + hdf5_error_text() + "; check that the file is readable");
    if (is_hdf5 == 0) not_a_trace("it is not an HDF5 file");

    Handle fapl = detail::file_access(false);
    file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.get()), H5Fclose);
    if (!file.valid()) {
      H5Eclear2(H5E_DEFAULT);
      file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
    }
    if (!file.valid())
      throw UserError("cannot open trace file '" + path + "': " + hdf5_error_text() +
                      "; if another program has it open for writing, wait for it to finish");
  }

  bool has_attribute(const char* name) const { return H5Aexists(file.get(), name) > 0; }

  // A string attribute, variable-length (as pfc writes it) or fixed-length.
  std::vector<std::string> read_strings(const char* name) const {
    if (!has_attribute(name)) not_a_trace(fmt::format("no root attribute '{}'", name));
    Handle attr(H5Aopen(file.get(), name, H5P_DEFAULT), H5Aclose);
    Handle type(attr.valid() ? H5Aget_type(attr.get()) : H5I_INVALID_HID, H5Tclose);
    Handle space(attr.valid() ? H5Aget_space(attr.get()) : H5I_INVALID_HID, H5Sclose);
    if (!type.valid() || !space.valid()) damaged(fmt::format("attribute '{}'", name));
    if (H5Tget_class(type.get()) != H5T_STRING) not_a_trace(fmt::format("root attribute '{}' is not text", name));
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if (n < 0) damaged(fmt::format("attribute '{}'", name));
    std::vector<std::string> values;
    if (n == 0) return values;

    Handle mem_type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_cset(mem_type.get(), H5Tget_cset(type.get()));
    if (H5Tis_variable_str(type.get()) > 0) {
      H5Tset_size(mem_type.get(), H5T_VARIABLE);
      std::vector<char*> texts(static_cast<std::size_t>(n), nullptr);
      if (H5Aread(attr.get(), mem_type.get(), texts.data()) < 0) damaged(fmt::format("attribute '{}'", name));
      for (char* t : texts) values.emplace_back(t ? t : "");
      H5Dvlen_reclaim(mem_type.get(), space.get(), H5P_DEFAULT, texts.data());
    } else {
      const std::size_t size = H5Tget_size(type.get());
      H5Tset_size(mem_type.get(), size);
      H5Tset_strpad(mem_type.get(), H5T_STR_NULLPAD);
      std::vector<char> buffer(size * static_cast<std::size_t>(n));
      if (H5Aread(attr.get(), mem_type.get(), buffer.data()) < 0) damaged(fmt::format("attribute '{}'", name));
      for (hssize_t i = 0; i < n; ++i) {
        const char* begin = buffer.data() + static_cast<std::size_t>(i) * size;
        values.emplace_back(begin, std::find(begin, begin + size, '\0'));
      }
    }
    return values;
  }
  std::string read_string(const char* name) const {
    std::vector<std::string> values = read_strings(name);
    if (values.size() != 1) not_a_trace(fmt::format("root attribute '{}' is not one string", name));
    return values.front();
  }
  double read_double(const char* name) const {
    if (!has_attribute(name)) not_a_trace(fmt::format("no root attribute '{}'", name));
    Handle attr(H5Aopen(file.get(), name, H5P_DEFAULT), H5Aclose);
    double value = 0;
    if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
      damaged(fmt::format("attribute '{}'", name));
    return value;
  }

  void read_metadata() {
    if (!has_attribute(detail::kAttrFormat)) not_a_trace("no root attribute 'format'");
    const std::string format = read_string(detail::kAttrFormat);
    if (format != detail::kFormat) {
      if (format.rfind("pfc-trace ", 0) == 0)
        throw UserError("trace file '" + path + "' has format '" + format + "', this pfc reads '" + detail::kFormat +
                        "'; read it with the pfc version that wrote it");
      not_a_trace("its format attribute is '" + format + "'");
    }
    metadata.case_name = read_string(detail::kAttrCaseName);
    metadata.case_hash = read_string(detail::kAttrCaseHash);
    metadata.case_text = read_string(detail::kAttrCaseText);
    metadata.window = read_double(detail::kAttrWindow);
    metadata.participants = read_strings(detail::kAttrParticipants);
    metadata.fields = read_strings(detail::kAttrFields);
  }

  Handle open_dataset(const char* name) const {
    if (H5Lexists(file.get(), name, H5P_DEFAULT) <= 0)
      throw UserError("trace file '" + path + "' has no dataset '" + name +
                      "'; the file is incomplete or was altered, record the run again");
    Handle dataset(H5Dopen2(file.get(), name, H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) damaged(std::string("dataset ") + name);
    return dataset;
  }
  std::uint64_t extent(const Handle& dataset, const char* name) const {
    Handle space(H5Dget_space(dataset.get()), H5Sclose);
    hsize_t n = 0;
    if (!space.valid() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
        H5Sget_simple_extent_dims(space.get(), &n, nullptr) < 0)
      damaged(std::string("dataset ") + name + " is not 1-D");
    return n;
  }

  void read_messages() {
    Handle messages = open_dataset(detail::kMessages);
    payload = open_dataset(detail::kPayload);
    rows_in_file = extent(messages, detail::kMessages);
    payload_extent = extent(payload, detail::kPayload);

    std::vector<Row> rows(rows_in_file);
    if (!rows.empty()) {
      Handle row_type = detail::make_row_type(false);
      if (H5Dread(messages.get(), row_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) < 0)
        damaged("reading /messages");
    }
    // Keep the rows up to the first one a crash left incomplete: one whose
    // bytes never reached the file (HDF5 reads those as zeros: a wrong seq,
    // or for row 0 kind and version 0, which no real header has) or one
    // whose payload did not. Before that, rows and payloads are complete.
    headers.reserve(rows.size());
    offsets.reserve(rows.size());
    for (const Row& r : rows) {
      if (r.seq != headers.size() || (r.kind == 0 && r.version == 0) || r.payload_offset > payload_extent ||
          r.payload_bytes > payload_extent - r.payload_offset)
        break;
      headers.push_back(detail::header_of(r));
      offsets.push_back(std::uint64_t{r.payload_offset});
    }
  }

  std::string field_name(std::uint32_t id) const {
    if (id < metadata.fields.size()) return metadata.fields[id];
    return fmt::format("field #{} (not in the case)", id);
  }
};

TraceReader::TraceReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  QuietErrors quiet;
  impl_->path = path;
  impl_->open();
  impl_->read_metadata();
  impl_->read_messages();
}

TraceReader::~TraceReader() {
  if (!impl_) return;
  QuietErrors quiet;
  impl_->payload.close();
  impl_->file.close();
}

const TraceMetadata& TraceReader::metadata() const { return impl_->metadata; }
std::size_t TraceReader::size() const { return impl_->headers.size(); }

const protocol::Header& TraceReader::header(std::size_t i) const {
  PFC_ASSERT(i < impl_->headers.size(), "trace '{}': message {} of {}", impl_->path, i, impl_->headers.size());
  return impl_->headers[i];
}

std::vector<std::byte> TraceReader::payload(std::size_t i) const {
  const Impl& m = *impl_;
  PFC_ASSERT(i < m.headers.size(), "trace '{}': message {} of {}", m.path, i, m.headers.size());
  hsize_t count = m.headers[i].payload_bytes;
  std::vector<std::byte> bytes(count);
  if (count == 0) return bytes;
  QuietErrors quiet;
  hsize_t offset = m.offsets[i];
  Handle file_space(H5Dget_space(m.payload.get()), H5Sclose);
  Handle mem_space(H5Screate_simple(1, &count, nullptr), H5Sclose);
  if (!file_space.valid() || !mem_space.valid() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &offset, nullptr, &count, nullptr) < 0 ||
      H5Dread(m.payload.get(), H5T_NATIVE_UINT8, mem_space.get(), file_space.get(), H5P_DEFAULT, bytes.data()) < 0)
    m.damaged(fmt::format("reading the payload of message {}", i));
  return bytes;
}

std::string TraceReader::summary() const {
  const Impl& m = *impl_;
  const TraceMetadata& md = m.metadata;
  std::string out;
  auto line = [&out](const std::string& s) { out += s + '\n'; };

  line(fmt::format("trace       {}", m.path));
  line(fmt::format("case        {} (hash {})", md.case_name, md.case_hash));
  line(fmt::format("window      {} s", md.window));
  line("participants");
  for (std::size_t i = 0; i < md.participants.size(); ++i) line(fmt::format("  {:>3}  {}", i, md.participants[i]));
  line("fields");
  for (std::size_t i = 0; i < md.fields.size(); ++i) line(fmt::format("  {:>3}  {}", i, md.fields[i]));

  std::map<std::uint16_t, std::uint64_t> per_kind;
  struct FieldUse {
    std::uint64_t count = 0, bytes = 0;
  };
  std::map<std::uint32_t, FieldUse> per_field;
  std::set<std::uint64_t> sync_points;
  std::uint64_t total_bytes = 0;
  for (const protocol::Header& h : m.headers) {
    ++per_kind[static_cast<std::uint16_t>(h.kind)];
    if (h.field != protocol::kNoField) {
      ++per_field[h.field].count;
      per_field[h.field].bytes += h.payload_bytes;
    }
    if (h.sync_point != protocol::kNoSyncPoint) sync_points.insert(h.sync_point);
    total_bytes += h.payload_bytes;
  }

  line(fmt::format("messages    {} ({} of payload)", m.headers.size(), human_bytes(total_bytes)));
  if (m.rows_in_file > m.headers.size())
    line(fmt::format("            {} more were recorded after the last flush and are incomplete",
                     m.rows_in_file - m.headers.size()));
  if (!per_kind.empty()) line("per kind      messages");
  for (const auto& [kind, count] : per_kind)
    line(fmt::format("  {:<12} {:>8}", protocol::to_string(static_cast<protocol::MessageKind>(kind)), count));
  if (!per_field.empty()) {
    line("per field     messages      payload");
    for (const auto& [field, use] : per_field)
      line(fmt::format("  {:<12} {:>8} {:>12}", m.field_name(field), use.count, human_bytes(use.bytes)));
  }
  if (sync_points.empty())
    line("sync points none");
  else
    line(fmt::format("sync points {} .. {} ({} distinct)", *sync_points.begin(), *sync_points.rbegin(),
                     sync_points.size()));
  return out;
}

}  // namespace pfc::trace
