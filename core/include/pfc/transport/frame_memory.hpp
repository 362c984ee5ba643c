#pragma once
// An opt-in for programs that receive many ZeroMQ frames. libzmq allocates
// every frame it receives; with glibc's default settings blocks of 1 MiB go
// back to the kernel when freed and are page-faulted in again for the next
// frame (docs/benchmarks.md, "glibc malloc and 1 MiB frames"). This keeps that
// memory in the process instead, through glibc's mallopt: a process-wide
// setting, so the library never makes it on its own. `pfc run` makes it for
// the coupler; a participant program calls it itself, first thing in main()
// (before its transport starts ZeroMQ's I/O thread, whose arena follows the
// settings), when it wants it (docs/architecture.md, "Buffers").
namespace pfc::transport {

enum class FrameMemory {
  coupler,      // receives every trace copy: blocks below 64 MiB from the heap, up to 512 MiB of free heap kept
  participant,  // blocks below 2 MiB (every frame pfc sends) from the heap, up to 64 MiB of free heap kept
};

void keep_received_frame_memory(FrameMemory process);

}  // namespace pfc::transport
