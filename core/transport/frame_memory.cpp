#include "pfc/transport/frame_memory.hpp"

#include <malloc.h>

namespace pfc::transport {

// The coupler's trace queue holds up to 512 MiB; a participant keeps less (it
// is the user's solver process, whose own memory counts more).
void keep_received_frame_memory(FrameMemory process) {
  const bool coupler = process == FrameMemory::coupler;
  ::mallopt(M_MMAP_THRESHOLD, coupler ? 64 << 20 : 2 << 20);
  ::mallopt(M_TRIM_THRESHOLD, coupler ? 512 << 20 : 64 << 20);
}

}  // namespace pfc::transport
