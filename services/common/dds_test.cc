// The QoS profiles on a real Fast DDS participant pair (shared memory / loopback, own domain).
#include "services/common/dds.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/topics.h"

namespace btrl::dds {
namespace {

// Domains 180..189: the service scripts use 100..177 and 190..229.
DdsOptions TestOptions(const char* name) {
  DdsOptions o;
  o.domain_id = 180 + static_cast<int>(getpid() % 10);
  o.name = name;
  return o;
}

// Collects the distinct keys a reader saw, so a test can wait for a count.
class KeySet {
 public:
  void Add(const std::string& k) {
    std::lock_guard<std::mutex> l(mu_);
    keys_.insert(k);
    cv_.notify_all();
  }
  size_t WaitFor(size_t n, double seconds) {
    std::unique_lock<std::mutex> l(mu_);
    cv_.wait_for(l, std::chrono::duration<double>(seconds), [&] { return keys_.size() >= n; });
    return keys_.size();
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::set<std::string> keys_;
};

template <typename W>
void WaitMatched(const W& w) {
  for (int i = 0; i < 500 && w.matched() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GT(w.matched(), 0) << "the reader was not discovered";
}

TEST(DdsProfilesTest, StatusReachesTheReaderFromMoreThanTenInstances) {
  auto sub = Participant::Create(TestOptions("status-reader"));
  auto pub = Participant::Create(TestOptions("status-writer"));
  ASSERT_TRUE(sub.ok() && pub.ok());
  KeySet seen;
  ASSERT_TRUE((*sub)->MakeReader<msg::WorkerStatusPubSubType>(
                     topics::kWorkerStatus, "status",
                     [&](const msg::WorkerStatus& s, const auto&) { seen.Add(s.worker_id().to_string()); })
                  .ok());
  auto w = (*pub)->MakeWriter<msg::WorkerStatusPubSubType>(topics::kWorkerStatus, "status");
  ASSERT_TRUE(w.ok());
  WaitMatched(*w);
  constexpr int kWorkers = 40;  // Fast DDS keeps 10 instances per endpoint unless told otherwise
  for (int i = 0; i < kWorkers; ++i) {
    msg::WorkerStatus s;
    s.worker_id("worker-" + std::to_string(i));
    ASSERT_TRUE(w->Write(s)) << i;
  }
  EXPECT_EQ(seen.WaitFor(kWorkers, 10), static_cast<size_t>(kWorkers));
}

TEST(DdsProfilesTest, WeightsOfManyRunsAllArrive) {
  auto sub = Participant::Create(TestOptions("weights-reader"));
  auto pub = Participant::Create(TestOptions("weights-writer"));
  ASSERT_TRUE(sub.ok() && pub.ok());
  KeySet seen;
  ASSERT_TRUE((*sub)->MakeReader<msg::PolicyWeightsPubSubType>(
                     topics::kWeights, "weights",
                     [&](const msg::PolicyWeights& p, const auto&) { seen.Add(std::to_string(p.run_id())); })
                  .ok());
  auto w = (*pub)->MakeWriter<msg::PolicyWeightsPubSubType>(topics::kWeights, "weights");
  ASSERT_TRUE(w.ok());
  WaitMatched(*w);
  constexpr int kRuns = 25;
  msg::PolicyWeights p;
  p.actor(std::vector<float>(70000, 0.5f));  // ~0.3 MB, fragmented
  for (int i = 0; i < kRuns; ++i) {
    p.run_id(i + 1);
    ASSERT_TRUE(w->Write(p)) << i;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(seen.WaitFor(kRuns, 15), static_cast<size_t>(kRuns));
}

}  // namespace
}  // namespace btrl::dds
