// Bounds on an MPMD job's start and end: mpi_job_watch.hpp.
#include "mpi_job_watch.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace pfc::transport {
namespace {

void touch(const std::string& path) {
  if (std::FILE* f = std::fopen(path.c_str(), "w")) std::fclose(f);
}

}  // namespace

void mark_mpi_started(const std::string& participant) {
  const char* dir = std::getenv(kMpiStartedDirVariable);
  if (dir && !participant.empty()) touch(std::string(dir) + "/" + participant);
}

void mark_coupler_failed() {
  if (const char* path = std::getenv(kMpiCouplerFailedVariable)) touch(path);
}

void leave_job_if_finalize_waits(std::chrono::milliseconds limit) {
  std::thread([limit] {
    std::this_thread::sleep_for(limit);
    std::fprintf(stderr,
                 "pfc: MPI_Finalize still waits for other programs of the MPMD job after %lld s; leaving without it, "
                 "so that mpirun stops the job\n",
                 static_cast<long long>(std::chrono::duration_cast<std::chrono::seconds>(limit).count()));
    std::_Exit(1);
  }).detach();
}

MpiStartWatchdog::MpiStartWatchdog(double seconds, std::string case_file, std::vector<std::string> participants)
    : limit_(std::chrono::milliseconds(static_cast<long long>(seconds * 1000))),
      case_file_(std::move(case_file)),
      participants_(std::move(participants)),
      thread_([this] {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!wake_.wait_for(lock, limit_, [this] { return done_; })) give_up();
      }) {}

MpiStartWatchdog::~MpiStartWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void MpiStartWatchdog::waiting_for(const std::string& participant, int application) {
  std::lock_guard<std::mutex> lock(mutex_);
  participant_ = participant;
  application_ = application;
}

void MpiStartWatchdog::give_up() {
  // MPI_Init waits for every program: who has not got there is known from the
  // markers; past MPI_Init, it is the participant of the pending intercommunicator.
  std::vector<std::pair<std::string, int>> missing;
  if (const char* dir = std::getenv(kMpiStartedDirVariable))
    for (std::size_t i = 0; i < participants_.size(); ++i)
      if (::access((std::string(dir) + "/" + participants_[i]).c_str(), F_OK) != 0)
        missing.emplace_back(participants_[i], static_cast<int>(i) + 1);
  if (missing.empty() && !participant_.empty()) missing.emplace_back(participant_, application_);
  const std::string advice = fmt::format("fix it, or raise transport.connect_timeout in {}",
                                         case_file_.empty() ? "the case file" : case_file_);
  const double seconds = std::chrono::duration<double>(limit_).count();
  if (missing.empty())
    std::fprintf(stderr, "pfc: the MPMD job did not start in %.3g s: MPI_Init waits for every program of it; %s\n",
                 seconds, advice.c_str());
  for (const auto& [name, app] : missing)
    std::fprintf(stderr,
                 "pfc: participant '%s' did not connect in %.3g s: application %d of the MPMD job has not started MPI "
                 "(its executable must be a pfc participant that connects at start-up); %s\n",
                 name.c_str(), seconds, app, advice.c_str());
  std::fflush(stderr);
  mark_coupler_failed();
  std::_Exit(1);
}

}  // namespace pfc::transport
