// The trace recorder. The layout is in trace_layout.hpp and docs/trace-format.md.
//
// Crash safety comes from HDF5's SWMR mode (single writer, multiple readers):
// once H5Fstart_swmr_write() has run, HDF5 orders its metadata writes so that
// the file on disk is a consistent HDF5 file at every moment, which is also
// what a reader finds after a kill -9 of the writer. On top of that, rows of
// /messages stay in memory until flush(), so a crash between two flushes
// leaves exactly the messages of the last flush (apart from windows with more
// than kMaxPendingRows messages, whose surplus rows are written early; the
// reader accepts only rows whose payload made it to the file).
//
// Speed: small payload pieces are gathered in a staging buffer and written in
// large blocks; pieces of kDirectBytes or more are handed to HDF5 straight from
// the caller's memory, and with no chunk cache and no fill value, HDF5 writes
// them to the file without an extra copy (trace_layout.hpp, file_access).
#include "pfc/trace/trace_writer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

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

// Payload pieces at least this large skip the staging buffer.
constexpr std::size_t kDirectBytes = std::size_t{256} << 10;
// Staged payload bytes are written when this much has gathered.
constexpr std::size_t kStagingBytes = std::size_t{4} << 20;
// Rows kept in memory between flushes before they are written anyway (~6.8 MB).
constexpr std::size_t kMaxPendingRows = 65536;

Handle string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  PFC_ASSERT(type.valid() && H5Tset_size(type.get(), H5T_VARIABLE) >= 0 && H5Tset_cset(type.get(), H5T_CSET_UTF8) >= 0,
             "cannot create the string type: {}", hdf5_error_text());
  return type;
}

}  // namespace

struct TraceWriter::Impl {
  std::string path;
  Handle file, messages, payload;
  Handle row_type = detail::make_row_type(false);

  std::vector<Row> pending_rows;                    // recorded messages whose rows are not in the file yet
  std::vector<std::byte> staged;                    // payload bytes not in the file yet (they follow `written_bytes`)
  std::uint64_t written_rows = 0;                   // rows of /messages in the file
  std::uint64_t written_bytes = 0;                  // bytes of /payload in the file
  hsize_t payload_extent = 0, messages_extent = 0;  // the datasets' extents
  hsize_t payload_reserve = 0;                      // the end of the message being recorded in /payload

  bool in_message = false;
  protocol::Header current;            // the message being recorded
  std::uint64_t current_offset = 0;    // where its payload starts in /payload
  std::uint64_t current_appended = 0;  // payload bytes of it received so far

  std::uint64_t recorded_messages = 0;
  std::uint64_t recorded_bytes = 0;

  [[noreturn]] void write_failed(const std::string& what) const {
    throw UserError("cannot write trace file '" + path + "' (" + what + "): " + hdf5_error_text() +
                    "; check free disk space and that nothing else writes the file");
  }

  void write_attribute(const char* name, hid_t type, hid_t space, const void* data) {
    Handle attr(H5Acreate2(file.get(), name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), type, data) < 0) write_failed(std::string("attribute ") + name);
  }
  void write_string(const char* name, const std::string& value) {
    Handle type = string_type();
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    const char* text = value.c_str();
    write_attribute(name, type.get(), space.get(), &text);
  }
  // A 1-D array of strings: index i is participant (or field) id i.
  void write_strings(const char* name, const std::vector<std::string>& values) {
    Handle type = string_type();
    const hsize_t n = values.size();
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
    std::vector<const char*> texts;
    for (const std::string& v : values) texts.push_back(v.c_str());
    static const char* const none = "";  // H5Awrite wants a buffer even for 0 elements
    write_attribute(name, type.get(), space.get(), texts.empty() ? &none : texts.data());
  }

  Handle create_dataset(const char* name, hid_t file_type, hsize_t chunk) {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
    Handle space(H5Screate_simple(1, &zero, &unlimited), H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    // No fill value: every byte we extend over is written by us, and without
    // one HDF5 writes new chunks directly instead of through a chunk buffer.
    if (!space.valid() || !dcpl.valid() || H5Pset_chunk(dcpl.get(), 1, &chunk) < 0 ||
        H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER) < 0)
      write_failed(std::string("dataset ") + name);
    Handle dataset(H5Dcreate2(file.get(), name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                   H5Dclose);
    if (!dataset.valid()) write_failed(std::string("dataset ") + name);
    return dataset;
  }

  // Appends `count` elements of `mem_type` to the end (`at`) of a 1-D dataset
  // whose extent is `extent`, extending it to at least `reserve` when it must
  // grow: a large payload comes in 1 MiB pieces, and one extension per message
  // instead of one per piece spares HDF5 metadata work (the reader only looks
  // at payload bytes that rows point to, which are always written before them).
  void append(const Handle& dataset, hsize_t at, hsize_t count, hid_t mem_type, const void* data, const char* name,
              hsize_t& extent, hsize_t reserve) {
    if (count == 0) return;
    const hsize_t end = at + count;
    if (end > extent) {
      const hsize_t grown = std::max(end, reserve);
      if (H5Dset_extent(dataset.get(), &grown) < 0) write_failed(std::string("extending ") + name);
      extent = grown;
    }
    Handle file_space(H5Dget_space(dataset.get()), H5Sclose);
    Handle mem_space(H5Screate_simple(1, &count, nullptr), H5Sclose);
    if (!file_space.valid() || !mem_space.valid() ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &at, nullptr, &count, nullptr) < 0 ||
        H5Dwrite(dataset.get(), mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data) < 0)
      write_failed(std::string("writing ") + name);
  }

  void write_payload(const void* data, std::size_t bytes) {
    append(payload, written_bytes, bytes, H5T_NATIVE_UINT8, data, "/payload", payload_extent, payload_reserve);
    written_bytes += bytes;
  }
  void write_staged() {
    write_payload(staged.data(), staged.size());
    staged.clear();
  }
  // Rows go after all payload bytes before them, so a row in the file always
  // points at payload bytes that are already there.
  void write_rows() {
    write_staged();
    append(messages, written_rows, pending_rows.size(), row_type.get(), pending_rows.data(), "/messages",
           messages_extent, 0);
    written_rows += pending_rows.size();
    pending_rows.clear();
  }
};

TraceWriter::TraceWriter(const std::string& path, const TraceMetadata& metadata) : impl_(std::make_unique<Impl>()) {
  QuietErrors quiet;
  Impl& m = *impl_;
  m.path = path;

  // SWMR needs the newest file format (checksummed metadata); such files are
  // readable by HDF5 1.10 and newer.
  Handle fapl = detail::file_access(true);
  m.file = Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!m.file.valid())
    throw UserError("cannot create trace file '" + path + "': " + hdf5_error_text() +
                    "; check that its directory exists and is writable, and that no other "
                    "program (a viewer, another run) has the file open");

  // Everything that is not appended later must exist before SWMR starts:
  // a SWMR writer cannot create objects or attributes.
  m.write_string(detail::kAttrFormat, detail::kFormat);
  m.write_string(detail::kAttrCaseName, metadata.case_name);
  m.write_string(detail::kAttrCaseHash, metadata.case_hash);
  m.write_string(detail::kAttrCaseText, metadata.case_text);
  {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    m.write_attribute(detail::kAttrWindow, H5T_NATIVE_DOUBLE, space.get(), &metadata.window);
  }
  m.write_strings(detail::kAttrParticipants, metadata.participants);
  m.write_strings(detail::kAttrFields, metadata.fields);

  Handle row_file_type = detail::make_row_type(true);
  m.messages = m.create_dataset(detail::kMessages, row_file_type.get(), detail::kMessagesChunk);
  m.payload = m.create_dataset(detail::kPayload, H5T_STD_U8LE, detail::kPayloadChunk);

  if (H5Fstart_swmr_write(m.file.get()) < 0) m.write_failed("starting SWMR mode");
  m.staged.reserve(kStagingBytes);
}

TraceWriter::~TraceWriter() {
  if (!impl_) return;
  QuietErrors quiet;
  Impl& m = *impl_;
  if (m.in_message)
    spdlog::warn("trace '{}': message {} was not finished; it is not in the trace", m.path, m.recorded_messages);
  try {
    m.write_rows();
    // An unfinished message may have left /payload reserved beyond its bytes.
    const hsize_t end = m.written_bytes;
    if (m.payload_extent > end && H5Dset_extent(m.payload.get(), &end) < 0) m.write_failed("trimming /payload");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  // Datasets first: the file id closes the file only once nothing in it is open.
  m.messages.close();
  m.payload.close();
  if (!m.file.close())
    spdlog::error("trace '{}': closing the file failed ({}); the trace may end at the last window", m.path,
                  hdf5_error_text());
}

void TraceWriter::begin_message(const protocol::Header& header) {
  Impl& m = *impl_;
  PFC_ASSERT(!m.in_message, "trace '{}': begin_message while message {} is unfinished", m.path, m.recorded_messages);
  m.current = header;
  m.current_offset = m.written_bytes + m.staged.size();
  m.payload_reserve = m.current_offset + header.payload_bytes;
  m.current_appended = 0;
  m.in_message = true;
}

void TraceWriter::append_payload(const void* data, std::size_t bytes) {
  Impl& m = *impl_;
  PFC_ASSERT(m.in_message, "trace '{}': append_payload outside a message", m.path);
  PFC_ASSERT(m.current_appended + bytes <= m.current.payload_bytes,
             "trace '{}': message {} gets more payload ({} + {} bytes) than its header says ({})", m.path,
             m.recorded_messages, m.current_appended, bytes, m.current.payload_bytes);
  if (bytes == 0) return;
  PFC_ASSERT(data != nullptr, "trace '{}': null payload of {} bytes", m.path, bytes);
  QuietErrors quiet;
  if (bytes >= kDirectBytes) {
    m.write_staged();  // keeps the file in recording order
    m.write_payload(data, bytes);
  } else {
    if (m.staged.size() + bytes > kStagingBytes) m.write_staged();
    const auto* p = static_cast<const std::byte*>(data);
    m.staged.insert(m.staged.end(), p, p + bytes);
  }
  m.current_appended += bytes;
}

void TraceWriter::end_message() {
  Impl& m = *impl_;
  PFC_ASSERT(m.in_message, "trace '{}': end_message outside a message", m.path);
  PFC_ASSERT(m.current_appended == m.current.payload_bytes,
             "trace '{}': message {} ended after {} payload bytes, its header says {}", m.path, m.recorded_messages,
             m.current_appended, m.current.payload_bytes);
  m.in_message = false;
  m.pending_rows.push_back(detail::make_row(m.current, m.recorded_messages, m.current_offset));
  ++m.recorded_messages;
  m.recorded_bytes += m.current.payload_bytes;
  if (m.pending_rows.size() >= kMaxPendingRows) {
    QuietErrors quiet;
    m.write_rows();
  }
}

void TraceWriter::record(const protocol::Header& header, const void* payload) {
  begin_message(header);
  append_payload(payload, header.payload_bytes);
  end_message();
}

void TraceWriter::flush() {
  Impl& m = *impl_;
  QuietErrors quiet;
  // An unfinished message keeps going: its bytes so far are written (they lie
  // past every row), its row comes with a later flush.
  m.write_rows();
  if (H5Fflush(m.file.get(), H5F_SCOPE_LOCAL) < 0) m.write_failed("flushing");
}

std::uint64_t TraceWriter::messages() const { return impl_->recorded_messages; }
std::uint64_t TraceWriter::payload_bytes() const { return impl_->recorded_bytes; }

}  // namespace pfc::trace
