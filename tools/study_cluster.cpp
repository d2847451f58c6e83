#include "tools/study_cluster.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string_view>

#ifdef OPSHOCK_WITH_MPI
#include <mpi.h>

#include <cstdio>
#include <vector>
#endif

namespace opshock::cli {

namespace {

// An MPI launcher sets one of these in every rank's environment.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

#ifdef OPSHOCK_WITH_MPI

constexpr int kTag = 1;

// Every call goes to the MPI library's PMPI_ entry points (the standard's profiling names):
// Ipopt's sequential MUMPS (libdmumps_seq) defines stubs named MPI_Init, MPI_Comm_rank and
// MPI_Finalize, which the dynamic linker would otherwise bind opshock's calls to.

// One message is text: "KIND POINT WAIT_STATUS TEXT..." (TEXT may hold spaces).
std::string encode(const ClusterMessage& m) {
  return std::to_string(static_cast<int>(m.kind)) + " " + std::to_string(m.point) + " " +
         std::to_string(m.wait_status) + " " + m.text;
}

ClusterMessage decode(const std::string& text, int source) {
  ClusterMessage m;
  m.source = source;
  int kind = 0;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%d %ld %d %n", &kind, &m.point, &m.wait_status, &consumed) < 3)
    throw std::runtime_error("MPI: a malformed study message from rank " +
                             std::to_string(source) + ": \"" + text + "\"");
  m.kind = static_cast<ClusterMessage::Kind>(kind);
  m.text = text.substr(static_cast<std::size_t>(consumed));
  return m;
}

class MpiCluster final : public StudyCluster {
 public:
  MpiCluster() {
    int initialized = 0;
    PMPI_Initialized(&initialized);
    if (!initialized) PMPI_Init(nullptr, nullptr);
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCluster() override { PMPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void send(int destination, const ClusterMessage& message) override {
    const std::string text = encode(message);
    PMPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, kTag,
             MPI_COMM_WORLD);
  }

  bool poll(ClusterMessage& message) override {
    int arrived = 0;
    MPI_Status status;
    PMPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &arrived, &status);
    if (!arrived) return false;
    message = take(status);
    return true;
  }

  ClusterMessage receive() override {
    MPI_Status status;
    PMPI_Probe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &status);
    return take(status);
  }

  [[noreturn]] void abort(int status) override {
    PMPI_Abort(MPI_COMM_WORLD, status);
    std::abort();  // MPI_Abort does not return
  }

 private:
  ClusterMessage take(const MPI_Status& probed) {
    int count = 0;
    PMPI_Get_count(&probed, MPI_CHAR, &count);
    std::vector<char> text(static_cast<std::size_t>(count));
    PMPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, kTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    return decode(std::string(text.begin(), text.end()), probed.MPI_SOURCE);
  }

  int rank_ = 0;
  int size_ = 1;
};

#endif  // OPSHOCK_WITH_MPI

}  // namespace

std::unique_ptr<StudyCluster> StudyCluster::join_if_launched() {
  if (!launched_by_mpi()) return nullptr;
#ifdef OPSHOCK_WITH_MPI
  auto cluster = std::make_unique<MpiCluster>();
  if (cluster->size() < 2) return nullptr;  // one rank: the local study (MPI ends with it)
  return cluster;
#else
  throw std::runtime_error(
      "this process was started by an MPI launcher (mpirun, srun), but this opshock was built "
      "without MPI, so every rank would run the whole study: install libopenmpi-dev and rebuild "
      "(CMake finds it; -DOPSHOCK_WITH_MPI=ON insists), or run the study without the launcher");
#endif
}

}  // namespace opshock::cli
