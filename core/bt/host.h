// Host: the per-episode world a tree's leaf nodes act on (a simulation, a robot bridge). A node
// type registered as Factory::Register<T, HostT> receives the instance's Host cast to HostT& in its
// constructor; the tree engine itself never calls into a Host.
//
// Ownership and thread safety: the caller owns the Host and keeps it alive for as long as any
// TreeInstance built with it; the engine neither copies nor locks it.
#pragma once

namespace btrl::bt {

class Host {
 public:
  virtual ~Host() = default;
};

}  // namespace btrl::bt
