// How `pfc run` starts a ZeroMQ run: the coupler in this process, bound to a
// socket in a fresh folder of /tmp (ipc) or to a TCP port, and the
// participants as its child processes, watched for an early death.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/transport/child_processes.hpp"
#include "pfc/transport/frame_memory.hpp"
#include "pfc/transport/launch.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace fs = std::filesystem;

namespace pfc::transport {

std::unique_ptr<HubTransport> make_zmq_hub(const HubOptions& options);  // zmq_transport.cpp

int launch_zmq(const LaunchRequest& request) {
  const CaseConfig& config = request.config;
  char ipc_template[] = "/tmp/pfc-XXXXXX";  // short: ipc paths are limited to ~100 characters
  const char* ipc_dir = ::mkdtemp(ipc_template);
  if (!ipc_dir) throw UserError("cannot create a folder in /tmp for the ipc sockets");
  struct RemoveDir {
    std::string path;
    ~RemoveDir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } remove_ipc{ipc_dir};

  // This process is pfc's own: it keeps the memory of the frames it receives.
  keep_received_frame_memory(FrameMemory::coupler);
  std::vector<std::string> names;
  for (const auto& p : config.participants) names.push_back(p.name);
  auto hub = make_zmq_hub({config.transport, names, ipc_dir, config.trace.enabled, config.path});

  ChildProcesses children;
  for (const auto& p : config.participants) {
    Environment env{{"PFC_PARTICIPANT", p.name}, {"PFC_ENDPOINT", hub->endpoint()}};
    env.insert(env.end(), request.environment.begin(), request.environment.end());
    env.insert(env.end(), p.env.begin(), p.env.end());
    children.start(p, env, request.log_file(p.name));
  }

  if (request.run_coupler(*hub, [&](int i) { return children.ended(i); })) {
    children.stop_all(10.0);
    int status = exit_code::kSuccess;
    for (std::size_t i = 0; i < config.participants.size(); ++i) {
      const int code = children.exit_code(static_cast<int>(i));
      if (code != 0) {
        std::fprintf(stderr, "pfc: participant '%s' exited with code %d after the run; its log %s ends with:\n%s",
                     config.participants[i].name.c_str(), code, children.log_file(static_cast<int>(i)).c_str(),
                     children.log_tail(static_cast<int>(i), 10).c_str());
        status = exit_code::kRunStopped;
      }
    }
    return status;
  }
  children.stop_all(3.0);
  for (std::size_t i = 0; i < config.participants.size(); ++i) {
    const std::string tail = children.log_tail(static_cast<int>(i), 6);
    if (!tail.empty())
      std::fprintf(stderr, "  %s (log %s):\n%s", config.participants[i].name.c_str(),
                   children.log_file(static_cast<int>(i)).c_str(), tail.c_str());
  }
  return exit_code::kRunStopped;
}

}  // namespace pfc::transport
