#pragma once
// The messages between the ranks of a study under MPI (`mpirun -n N opshock study ...`): rank 0
// hands out the points one at a time, the other ranks ask for one whenever they have a free
// slot and report each point's end. Built with MPI when CMake found it (OPSHOCK_WITH_MPI);
// without it, a process launched by mpirun or srun is refused rather than running the whole
// study once per rank.

#include <memory>
#include <string>
#include <utility>

namespace opshock::cli {

struct ClusterMessage {
  enum Kind : int {
    kRequest = 1,  // worker -> 0: a slot is free, send a point
    kAssign,       // 0 -> worker: run `point` (-1: there is none left, ask no more)
    kDone,         // worker -> 0: `point` ended with `wait_status` (or `text`: it did not start)
    kDeclined,     // worker -> 0: `point` was not started (a stop signal came first)
    kBye,          // worker -> 0: nothing runs here any more, no message follows
    kStop,         // 0 -> worker: forward signal `wait_status` to the running points
    kFolder,       // 0 -> all: the study's work folder is `text` ("" : the study did not start)
  };
  int source = 0;
  Kind kind = kRequest;
  long point = -1;
  int wait_status = 0;
  std::string text;
};

inline ClusterMessage cluster_message(int source, ClusterMessage::Kind kind, long point = -1,
                                      int wait_status = 0, std::string text = {}) {
  ClusterMessage m;
  m.source = source;
  m.kind = kind;
  m.point = point;
  m.wait_status = wait_status;
  m.text = std::move(text);
  return m;
}

class StudyCluster {
 public:
  // The cluster when this process was started by an MPI launcher (OpenMPI's mpirun, or a PMI/
  // PMIx launcher such as Slurm's srun) and there is more than one rank; nullptr otherwise.
  // Throws std::runtime_error when launched so but built without MPI.
  static std::unique_ptr<StudyCluster> join_if_launched();
  virtual ~StudyCluster() = default;

  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void send(int destination, const ClusterMessage& message) = 0;
  // The next message for this rank if one has arrived (returns true), without waiting.
  virtual bool poll(ClusterMessage& message) = 0;
  // Waits for the next message.
  virtual ClusterMessage receive() = 0;
  // Ends every rank at once (after an error on one of them).
  [[noreturn]] virtual void abort(int status) = 0;
};

}  // namespace opshock::cli
