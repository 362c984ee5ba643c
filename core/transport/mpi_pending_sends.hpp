#pragma once
// MPI sends still under way, each with the bytes it reads from (kept alive
// until MPI is done with them). Internal to the MPI transport.
#include <mpi.h>

#include <cstddef>
#include <list>
#include <memory>

namespace pfc::transport {

class MpiPendingSends {
 public:
  void add(MPI_Request request, std::shared_ptr<const void> owner, std::size_t bytes) {
    pending_.push_back({request, std::move(owner), bytes});
    bytes_ += bytes;
  }
  // Completes (and releases the bytes of) every send MPI has finished.
  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      if (done) {
        bytes_ -= it->bytes;
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }
  bool empty() const { return pending_.empty(); }
  std::size_t bytes() const { return bytes_; }

 private:
  struct Pending {
    MPI_Request request;
    std::shared_ptr<const void> owner;
    std::size_t bytes;
  };
  std::list<Pending> pending_;
  std::size_t bytes_ = 0;
};

}  // namespace pfc::transport
