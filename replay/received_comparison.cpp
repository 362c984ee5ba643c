#include "received_comparison.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::replay {

ReceivedComparison::ReceivedComparison(const std::string& csv_path) {
  if (csv_path.empty()) return;
  csv_ = std::fopen(csv_path.c_str(), "w");
  if (!csv_)
    throw UserError(fmt::format("cannot write the comparison file '{}': {}; give another --comparison", csv_path,
                                std::strerror(errno)));
  std::fprintf(csv_, "window,field,elements,bitwise_equal,max_abs_difference,worst_element\n");
}

ReceivedComparison::~ReceivedComparison() {
  if (csv_) std::fclose(csv_);
}

bool ReceivedComparison::compare(const RecordedRun& run, const std::string& field, const client::FieldView& received) {
  const protocol::Header& got = *received.header;
  FieldDeviation& d = by_field_[field];
  RecordedMessage rec;
  if (!run.recorded(field, got.sync_point, rec)) {
    ++d.missing_in_trace;
    return true;  // nothing to compare with (a trace cut short)
  }
  ++d.arrays;
  const bool same_shape = rec.header.element_type == got.element_type && rec.header.rank == got.rank &&
                          rec.header.shape == got.shape && rec.payload.size() == got.payload_bytes;
  double max_diff = 0;
  std::uint64_t worst = 0;
  bool equal = same_shape && std::memcmp(rec.payload.data(), received.bytes, rec.payload.size()) == 0;
  if (!same_shape) {
    max_diff = std::numeric_limits<double>::infinity();
  } else if (!equal && got.element_type == protocol::ElementType::f64) {
    const auto* a = reinterpret_cast<const double*>(rec.payload.data());
    const double* b = received.f64();
    for (std::uint64_t i = 0; i < got.element_count(); ++i) {
      const double diff = std::abs(a[i] - b[i]);
      if (diff > max_diff || (std::isnan(diff) && !std::isnan(max_diff))) {
        max_diff = diff;
        worst = i;
      }
    }
  } else if (!equal) {
    max_diff = std::numeric_limits<double>::infinity();  // not f64: only bitwise
  }
  if (equal) ++d.bitwise_equal;
  if (!equal && d.first_difference.empty()) {
    if (!same_shape) {
      d.first_difference =
          fmt::format("{} of window {} is {} of {} elements, the trace recorded {} of {} elements", field,
                      got.sync_point, protocol::to_string(got.element_type), got.element_count(),
                      protocol::to_string(rec.header.element_type), rec.header.element_count());
    } else {
      const std::uint64_t cols = got.rank >= 2 ? got.shape[got.rank - 1] : 1;
      // The column by its name in protocols/fields.md, for a field of that table.
      const protocol::fields::FieldSpec* spec = protocol::fields::find(field.c_str());
      const char* column = spec && spec->width == cols ? protocol::fields::column_name(*spec, worst % cols) : nullptr;
      d.first_difference = fmt::format(
          "{} of window {} differs from the trace by up to {:.6g}, first largest at row {} column {}{}", field,
          got.sync_point, max_diff, worst / cols, worst % cols, column ? fmt::format(" ({})", column) : std::string());
    }
  }
  if (max_diff > d.max_abs_difference || (std::isnan(max_diff) && !std::isnan(d.max_abs_difference))) {
    d.max_abs_difference = max_diff;
    d.worst_window = got.sync_point;
    d.worst_element = worst;
  }
  if (csv_)
    std::fprintf(csv_, "%llu,%s,%llu,%d,%.17g,%llu\n", static_cast<unsigned long long>(got.sync_point), field.c_str(),
                 static_cast<unsigned long long>(got.element_count()), equal ? 1 : 0, max_diff,
                 static_cast<unsigned long long>(worst));
  return equal;
}

std::string ReceivedComparison::summary() const {
  std::string out;
  for (const auto& [field, d] : by_field_) {
    out += fmt::format("  {}: {} arrays compared with the trace, {} bitwise equal, largest |difference| {:.6g}", field,
                       d.arrays, d.bitwise_equal, d.max_abs_difference);
    if (d.max_abs_difference > 0) out += fmt::format(" (window {}, element {})", d.worst_window, d.worst_element);
    if (d.missing_in_trace) out += fmt::format("; {} not in the trace", d.missing_in_trace);
    out += "\n";
  }
  return out.empty() ? std::string("  (nothing received)\n") : out;
}

}  // namespace pfc::replay
