#pragma once
// The known arrays the test participants exchange: the value of element i of
// field `name` written in window k is a fixed function of (name, k, i), so the
// receiver (and a test reading the trace) can check every value bitwise.
#include <cstdint>
#include <string>
#include <vector>

namespace pfc::dummy {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline std::uint64_t field_seed(const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Values in [k, k+1): the window can be read off a value when debugging a trace.
inline void fill(const std::string& field, std::uint64_t window, std::vector<double>& out) {
  const std::uint64_t seed = field_seed(field) ^ (window << 40);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<double>(window) + static_cast<double>(splitmix64(seed + i) >> 11) * 0x1.0p-53;
}

}  // namespace pfc::dummy
