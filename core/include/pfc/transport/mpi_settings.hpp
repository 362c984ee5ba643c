#pragma once
// The MPI transport's keys in the case file (docs/case-file.md, "transport").
#include <string>
#include <vector>

#include "pfc/transport/transport_section.hpp"

namespace pfc::transport {

struct MpiSettings final : TransportSettings {
  std::vector<std::string> mpirun_args;  // mpirun_args: extra arguments for mpirun
};

}  // namespace pfc::transport
