// BtlogLogger: a StatusObserver that writes an episode's status transitions to a `.btlog` file in
// the format of BehaviorTree.CPP v4's FileLogger2 (protocol 1), which Groot2 replays. Layout, every
// integer little-endian:
//
//   "BTCPP4-FileLogger2"   18 bytes, no NUL
//   uint8   protocol       1
//   int32   N              length of the tree XML
//   N bytes tree XML       ExpandedTreeXml(tree): what BT.CPP's WriteTreeToXML(tree, metadata)
//                          writes, each node with its _uid (and SubTrees with _fullpath)
//   int64   start          wall-clock start, microseconds since the Unix epoch
//   9-byte records         per transition: 6 bytes microseconds since the start (low 48 bits),
//                          uint16 node uid, uint8 new status (0 IDLE, 1 RUNNING, 2 SUCCESS,
//                          3 FAILURE, 4 SKIPPED)
//
// Record times are the instance clock (a simulated clock in btrl's episodes) minus the clock
// origin, so a replay shows simulated time. Records are buffered and written when the buffer fills
// and on Close(); nothing runs in the background (BT.CPP uses a writer thread; btrl's episodes are
// deterministic and single-threaded).
//
//   BTRL_ASSIGN_OR_RETURN(auto log, BtlogLogger::Open("episode.btlog", *tree));
//   instance->SetStatusObserver(log.get());
//   ... ticks ...
//   BTRL_RETURN_IF_ERROR(log->Close());
//
// Thread safety: like the instance it observes.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/bt/node_status.h"
#include "core/bt/status_observer.h"
#include "core/bt/tree.h"
#include "core/common/status.h"

namespace btrl::bt {

struct BtlogOptions {
  // The header's start time in microseconds since the Unix epoch; < 0: now (system clock).
  int64_t start_unix_micros = -1;
  // The instance-clock time recorded as 0; < 0: the first transition's time.
  int64_t clock_origin_micros = -1;
};

class BtlogLogger : public StatusObserver {
 public:
  // Creates (truncates) `path` and writes the header. Fails when the extension is not .btlog
  // (Groot2 opens only those), the file cannot be written, or the tree has more nodes than the
  // format's 16-bit uids hold.
  static StatusOr<std::unique_ptr<BtlogLogger>> Open(const std::string& path, const Tree& tree,
                                                     const BtlogOptions& options = {});
  ~BtlogLogger() override;  // Close()s, ignoring errors

  void OnStatusChange(const StatusChange& change) override;

  // Writes the buffered records and closes the file: the first write error, naming the file.
  // Later transitions are dropped.
  Status Close();

  int64_t transitions() const { return transitions_; }

 private:
  BtlogLogger(std::string path, std::FILE* file, int64_t origin);
  Status Flush();

  std::string path_;
  std::FILE* file_;
  int64_t origin_;
  std::string buffer_;
  Status error_;
  int64_t transitions_ = 0;
};

// The expanded tree as BehaviorTree.CPP's WriteTreeToXML(tree, add_metadata) writes it: one
// <BehaviorTree ID=... _fullpath=...> for the main tree and one per SubTree instance (in pre-order),
// every node with name, _uid and its port values (literals, {keys}, learn(lo, hi)) and scripted
// conditions; a SubTree node is <SubTree ID=... _fullpath=... _uid=.../> in its parent; then a
// TreeNodesModel with the registered node types the tree uses.
std::string ExpandedTreeXml(const Tree& tree);

// A .btlog read back (for tests and tools).
struct Btlog {
  struct Transition {
    int64_t micros;  // since the start
    int uid;
    NodeStatus status;
  };
  int protocol = 0;
  std::string xml;
  int64_t start_unix_micros = 0;
  std::vector<Transition> transitions;
};

// Fails with DataLoss naming the offset on a wrong magic, a truncated header, a status byte out of
// range or a trailing partial record.
StatusOr<Btlog> ParseBtlog(std::string_view bytes);

}  // namespace btrl::bt
