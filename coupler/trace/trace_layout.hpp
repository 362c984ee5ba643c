#pragma once
// Private to pfc_trace: the on-disk layout of a trace, shared by the writer
// and the reader so the two cannot drift apart. docs/trace-format.md describes
// the same layout for people reading traces with h5py or h5dump; change both
// together, and bump kFormat when an old reader could misread a new file.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>

#include "hdf5_handle.hpp"
#include "pfc/core/assert.hpp"
#include "pfc/protocol/header.hpp"

namespace pfc::trace::detail {

inline constexpr const char* kFormat = "pfc-trace 1";  // root attribute "format"

// Root attributes.
inline constexpr const char* kAttrFormat = "format";
inline constexpr const char* kAttrCaseName = "case_name";
inline constexpr const char* kAttrCaseHash = "case_hash";
inline constexpr const char* kAttrCaseText = "case_text";
inline constexpr const char* kAttrWindow = "window";  // [s]
inline constexpr const char* kAttrParticipants = "participants";
inline constexpr const char* kAttrFields = "fields";

inline constexpr const char* kMessages = "/messages";
inline constexpr const char* kPayload = "/payload";

// One row of /messages, in memory laid out exactly as in the file (packed, no
// padding). The memory type then equals the file type on little-endian
// machines and HDF5 copies rows without a conversion pass; a converting write
// costs ~3 ms even for one row (HDF5 clears a 1 MiB background buffer), which
// would be paid at every flush.
#pragma pack(push, 1)
struct Row {
  std::uint64_t seq;  // row index: lets the reader spot rows a crash left unwritten
  std::uint16_t kind;
  std::uint16_t sender;
  std::uint16_t receiver;
  std::uint32_t field;
  std::uint64_t sync_point;
  double time;  // [s]
  std::uint8_t element_type;
  std::uint8_t rank;
  std::uint64_t shape[protocol::kMaxRank];
  std::uint64_t payload_bytes;
  std::uint64_t payload_checksum;
  std::uint64_t payload_offset;  // first byte of the payload in /payload
  // The rest of the header, so header(i) gives back exactly what was recorded.
  std::uint16_t version;
  std::uint16_t flags;
  std::uint64_t header_checksum;
};
#pragma pack(pop)
static_assert(sizeof(Row) == 104, "Row must have no padding: it is the file's row layout");

// A message's row, and back. Rows are packed, so their members are only ever
// copied by value, never bound to references (which would be misaligned).
inline Row make_row(const protocol::Header& h, std::uint64_t seq, std::uint64_t payload_offset) {
  Row r{};
  r.seq = seq;
  r.kind = static_cast<std::uint16_t>(h.kind);
  r.sender = h.sender;
  r.receiver = h.receiver;
  r.field = h.field;
  r.sync_point = h.sync_point;
  r.time = h.time;
  r.element_type = static_cast<std::uint8_t>(h.element_type);
  r.rank = h.rank;
  for (int i = 0; i < protocol::kMaxRank; ++i) r.shape[i] = h.shape[i];
  r.payload_bytes = h.payload_bytes;
  r.payload_checksum = h.payload_checksum;
  r.payload_offset = payload_offset;
  r.version = h.version;
  r.flags = h.flags;
  r.header_checksum = h.header_checksum;
  return r;
}

inline protocol::Header header_of(const Row& r) {
  protocol::Header h;  // magic is implied: every recorded header had kMagic
  h.version = r.version;
  h.kind = static_cast<protocol::MessageKind>(r.kind);
  h.sender = r.sender;
  h.receiver = r.receiver;
  h.field = r.field;
  h.sync_point = r.sync_point;
  h.time = r.time;
  h.element_type = static_cast<protocol::ElementType>(r.element_type);
  h.rank = r.rank;
  h.flags = r.flags;
  for (int i = 0; i < protocol::kMaxRank; ++i) h.shape[i] = r.shape[i];
  h.payload_bytes = r.payload_bytes;
  h.payload_checksum = r.payload_checksum;
  h.header_checksum = r.header_checksum;
  return h;
}

// Rows per chunk of /messages: ~100 kB chunks, small enough for short traces,
// large enough that the chunk index stays tiny.
inline constexpr hsize_t kMessagesChunk = 1024;
// Bytes per chunk of /payload. Each chunk costs ~20 us to allocate and index,
// so large arrays want few of them (8 MB arrays trace ~15 % faster with 4 MiB
// chunks than with 1 MiB); the price is up to one chunk of allocated but
// unused space at the end of the file, which file systems keep sparse.
inline constexpr hsize_t kPayloadChunk = hsize_t{4} << 20;

// File access properties for traces. No raw-data chunk cache: rows and
// payloads are written once and read once, so caching gains nothing, and a
// chunk that cannot be cached (and has no fill value, see the writer) goes
// straight between the caller's buffer and the file, sparing a copy of every
// payload byte. HDF5 1.10.8 takes this setting from the file access
// properties; a per-dataset H5Pset_chunk_cache at H5Dcreate2 is not applied.
// `swmr_format` selects the newest file format, which SWMR writing needs.
inline Handle file_access(bool swmr_format) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  PFC_ASSERT(fapl.valid() && H5Pset_cache(fapl.get(), 0, 521, 0, 0.75) >= 0,
             "cannot set up the file access properties: {}", hdf5_error_text());
  if (swmr_format)
    PFC_ASSERT(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) >= 0,
               "cannot select the newest file format: {}", hdf5_error_text());
  return fapl;
}

// Builds the compound type of a row; `file` picks the little-endian on-disk
// form, otherwise the native in-memory form of Row. Both use Row's offsets.
inline Handle make_row_type(bool file) {
  const hsize_t rank_dims[1] = {protocol::kMaxRank};
  Handle shape_type(H5Tarray_create2(file ? H5T_STD_U64LE : H5T_NATIVE_UINT64, 1, rank_dims), H5Tclose);
  PFC_ASSERT(shape_type.valid(), "cannot create the shape array type: {}", hdf5_error_text());

  struct Member {
    const char* name;
    std::size_t offset;
    hid_t native_type;
    hid_t file_type;
  };
  const Member members[] = {
      {"seq", offsetof(Row, seq), H5T_NATIVE_UINT64, H5T_STD_U64LE},
      {"kind", offsetof(Row, kind), H5T_NATIVE_UINT16, H5T_STD_U16LE},
      {"sender", offsetof(Row, sender), H5T_NATIVE_UINT16, H5T_STD_U16LE},
      {"receiver", offsetof(Row, receiver), H5T_NATIVE_UINT16, H5T_STD_U16LE},
      {"field", offsetof(Row, field), H5T_NATIVE_UINT32, H5T_STD_U32LE},
      {"sync_point", offsetof(Row, sync_point), H5T_NATIVE_UINT64, H5T_STD_U64LE},
      {"time", offsetof(Row, time), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE},
      {"element_type", offsetof(Row, element_type), H5T_NATIVE_UINT8, H5T_STD_U8LE},
      {"rank", offsetof(Row, rank), H5T_NATIVE_UINT8, H5T_STD_U8LE},
      {"shape", offsetof(Row, shape), shape_type.get(), shape_type.get()},
      {"payload_bytes", offsetof(Row, payload_bytes), H5T_NATIVE_UINT64, H5T_STD_U64LE},
      {"payload_checksum", offsetof(Row, payload_checksum), H5T_NATIVE_UINT64, H5T_STD_U64LE},
      {"payload_offset", offsetof(Row, payload_offset), H5T_NATIVE_UINT64, H5T_STD_U64LE},
      {"version", offsetof(Row, version), H5T_NATIVE_UINT16, H5T_STD_U16LE},
      {"flags", offsetof(Row, flags), H5T_NATIVE_UINT16, H5T_STD_U16LE},
      {"header_checksum", offsetof(Row, header_checksum), H5T_NATIVE_UINT64, H5T_STD_U64LE},
  };
  Handle type(H5Tcreate(H5T_COMPOUND, sizeof(Row)), H5Tclose);
  PFC_ASSERT(type.valid(), "cannot create the row type: {}", hdf5_error_text());
  for (const Member& m : members)
    PFC_ASSERT(H5Tinsert(type.get(), m.name, m.offset, file ? m.file_type : m.native_type) >= 0,
               "cannot add member {} to the row type: {}", m.name, hdf5_error_text());
  return type;
}

}  // namespace pfc::trace::detail
