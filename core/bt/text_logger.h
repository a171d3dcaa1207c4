// TextLogger: a StatusObserver that writes one line per node status transition, in the shape of
// BehaviorTree.CPP's StdCoutLogger:
//
//   [0.120]: MoveRelative              RUNNING -> SUCCESS
//
// The time is in seconds on the instance clock, relative to the origin (the first transition's
// time unless given); the name is the node's XML name, else its ID, padded to 25 characters.
//
//   TextLogger log(tree, std::cout);
//   instance->SetStatusObserver(&log);
//
// Thread safety: like the instance it observes. The stream must outlive the logger; write errors
// show in the stream's state.
#pragma once

#include <cstdint>
#include <ostream>

#include "core/bt/status_observer.h"
#include "core/bt/tree.h"

namespace btrl::bt {

class TextLogger : public StatusObserver {
 public:
  // `clock_origin_micros` < 0: the first transition's time is 0.000.
  TextLogger(const Tree& tree, std::ostream& out, int64_t clock_origin_micros = -1);

  void OnStatusChange(const StatusChange& change) override;

  int64_t transitions() const { return transitions_; }

 private:
  const Tree& tree_;
  std::ostream& out_;
  int64_t origin_;
  int64_t transitions_ = 0;
};

}  // namespace btrl::bt
