#pragma once
// Private to pfc_trace: the little the writer and the reader need around the
// HDF5 C API. Every hid_t is owned by a Handle so an exception never leaks an
// open file (a leaked file id keeps the file locked and, for a SWMR writer,
// marked "open for writing"). HDF5's habit of printing its error stack to
// stderr is switched off while we call it; instead the innermost message of
// the stack goes into our exception, next to the path and what to do.
#include <hdf5.h>

#include <string>
#include <utility>

namespace pfc::trace::detail {

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { close(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      close();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now and reports whether HDF5 managed it (for the file: whether the
  // last metadata reached the disk). Closing an invalid handle succeeds.
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(std::exchange(id_, H5I_INVALID_HID));
    return status >= 0;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Silences HDF5's automatic error printing for the current thread (the
// thread-safe library keeps one error stack per thread) and restores it after.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The most specific description on the current error stack (its deepest
// entry), then clears the stack so the next failure starts fresh. When that
// entry reports a failed system call ("... errno = 2, error message = 'No such
// file or directory', ..."), only the system's message is kept: it is the
// part a user can act on.
inline std::string hdf5_error_text() {
  std::string text;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &text);
  H5Eclear2(H5E_DEFAULT);
  if (text.empty()) return "HDF5 gave no reason";
  const std::string system_marker = "error message = '";
  const std::size_t begin = text.find(system_marker);
  if (begin != std::string::npos) {
    const std::size_t from = begin + system_marker.size();
    const std::size_t end = text.find('\'', from);
    if (end != std::string::npos) return text.substr(from, end - from);
  }
  for (char& c : text)
    if (c == '\n') c = ' ';
  return "HDF5: " + text;
}

}  // namespace pfc::trace::detail
