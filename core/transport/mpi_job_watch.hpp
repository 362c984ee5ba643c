#pragma once
// Bounds on the waits of an MPMD job that MPI itself never ends (internal to
// the MPI transport). Open MPI's MPI_Init and MPI_Finalize wait for every
// program of the job, without a time limit: a participant that never starts
// MPI (hung before it, or not a pfc program) held the job at start-up, and one
// stuck in its solver held it at the end, after the coupler had failed.
//
// `pfc run` (its MPI launch, mpi_launch.cpp) and the programs it starts agree
// on two paths, passed in the environment:
// - PFC_MPI_STARTED_DIR, a folder emptied before mpirun starts: a participant
//   leaves a file of its name there just before MPI_Init (mark_mpi_started), so
//   that the coupler can name one that never got there (MpiStartWatchdog);
// - PFC_MPI_COUPLER_FAILED, a file the coupler creates when the run failed and
//   the participants have been told (mark_coupler_failed). `pfc run` stops the
//   job if it still runs transport.timeout later: Open MPI 4.1's mpirun can
//   itself hang (in PMIx_server_finalize) when it aborts a job whose other
//   processes wait in MPI_Finalize. After a successful run no limit applies:
//   participants that said bye may still be writing their results.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace pfc::transport {

inline constexpr const char* kMpiStartedDirVariable = "PFC_MPI_STARTED_DIR";        // folder of start markers
inline constexpr const char* kMpiCouplerFailedVariable = "PFC_MPI_COUPLER_FAILED";  // created when the run failed

void mark_mpi_started(const std::string& participant);  // best effort: without it the message is less precise
void mark_coupler_failed();

// After `limit`, leaves the process (exit code 1) with a message, so that
// mpirun stops the job; for jobs not started by `pfc run`. Call just before a
// MPI_Finalize that may wait for a program that never gets there.
void leave_job_if_finalize_waits(std::chrono::milliseconds limit);

// The coupler's start-up (MPI_Init, the intercommunicators) within
// transport.connect_timeout: otherwise it names who has not started MPI and
// leaves the job, and mpirun then stops the rest.
class MpiStartWatchdog {
 public:
  MpiStartWatchdog(double seconds, std::string case_file, std::vector<std::string> participants);
  ~MpiStartWatchdog();  // start-up done
  MpiStartWatchdog(const MpiStartWatchdog&) = delete;
  MpiStartWatchdog& operator=(const MpiStartWatchdog&) = delete;
  // The intercommunicator with this participant (application `application`) is being formed.
  void waiting_for(const std::string& participant, int application);

 private:
  [[noreturn]] void give_up();
  std::chrono::milliseconds limit_;
  std::string case_file_;
  std::vector<std::string> participants_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::string participant_;
  int application_ = 0;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace pfc::transport
