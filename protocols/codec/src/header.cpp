#include "pfc/protocol/header.hpp"

namespace pfc::protocol {

std::size_t element_size(ElementType t) {
  switch (t) {
    case ElementType::none: return 0;
    case ElementType::u8: return 1;
    case ElementType::i32: return 4;
    case ElementType::i64: return 8;
    case ElementType::f32: return 4;
    case ElementType::f64: return 8;
  }
  return 0;
}

std::string_view to_string(MessageKind k) {
  switch (k) {
    case MessageKind::hello: return "hello";
    case MessageKind::welcome: return "welcome";
    case MessageKind::advance: return "advance";
    case MessageKind::data: return "data";
    case MessageKind::ack: return "ack";
    case MessageKind::error: return "error";
    case MessageKind::bye: return "bye";
    case MessageKind::heartbeat: return "heartbeat";
  }
  return "unknown";
}

std::string_view to_string(ElementType t) {
  switch (t) {
    case ElementType::none: return "none";
    case ElementType::u8: return "u8";
    case ElementType::i32: return "i32";
    case ElementType::i64: return "i64";
    case ElementType::f32: return "f32";
    case ElementType::f64: return "f64";
  }
  return "unknown";
}

std::uint64_t Header::element_count() const {
  if (element_type == ElementType::none) return 0;
  std::uint64_t n = 1;
  for (int i = 0; i < rank; ++i) n *= shape[i];
  return n;
}

}  // namespace pfc::protocol
