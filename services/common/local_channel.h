// The same-host action channel: central inference's request/reply between a worker and a learner
// slot over a Unix-domain SOCK_SEQPACKET socket, beside DDS.
//
// Why: at max_policy_lag 0 every decision is a round trip that waits on the previous update, so it
// cannot be batched. Over Fast DDS on one host each round trip wakes four threads (each side's
// shared-memory receive thread, then the waiting slot or worker thread) and sends a duplicate over
// UDP loopback; on this paravirtualised VM each wake-up is a hypercall, and the sweep's service
// overhead was mostly those (docs/service-measurements.md). Over a socket the waiting thread itself
// is woken: two wake-ups per round trip. Measured: about 17 us of CPU per round trip here.
//
// Where: only between processes that both use the one-host DDS profile (btrl_local) without
// DDS-Security. btrl_local reaches peers on this host only, so they share its filesystem; network
// namespaces and other hosts use btrl_udp / btrl_net, which keep every message on DDS, and DDS-Security's
// access control is not bypassed. The socket lives in /tmp/btrl-<uid> (mode 0700, owned by this
// user; a directory that is not is refused) and a connection from another user is refused
// (SO_PEERCRED). Everything else (assignments, summaries, placements, weights, checkpoints) stays
// on DDS, and so does a request whenever the channel is missing or fails: the worker falls back
// to DDS for that request, and the learner's answers to repeats make that safe.
//
// Messages are the IDL types in their DDS serialisation (Encode/Decode), so both paths validate
// the same bytes the same way.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "core/common/status.h"
#include "services/common/dds.h"

namespace btrl::dds {

// Largest message either side sends or accepts; a larger request goes over DDS.
inline constexpr size_t kLocalMaxMessage = 64 * 1024;  // a request is at most a few KB; the socket buffer holds this

// Whether a process with these options may use the channel: profile btrl_local, DDS-Security off
// (after $BTRL_DDS_SECURITY).
bool LocalChannelAllowed(const DdsOptions& options);

// /tmp/btrl-<uid>/d<domain>-<hash of learner_id>.sock; an error if the directory cannot be made
// or is not this user's alone.
StatusOr<std::string> LocalChannelPath(int domain_id, std::string_view learner_id);

class LocalConnection {
 public:
  enum class Received { kMessage, kTimeout, kClosed };

  LocalConnection() = default;
  explicit LocalConnection(int fd) : fd_(fd) {}
  LocalConnection(LocalConnection&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  LocalConnection& operator=(LocalConnection&& o) noexcept;
  LocalConnection(const LocalConnection&) = delete;
  LocalConnection& operator=(const LocalConnection&) = delete;
  ~LocalConnection() { Close(); }

  // Connects to a listener's path. Fails if none listens there (a learner elsewhere, or gone).
  static StatusOr<LocalConnection> Connect(const std::string& path);

  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void Close();
  // One message; false if the peer is gone or the message is larger than kLocalMaxMessage (the
  // connection is then unusable for that message only).
  bool Send(std::string_view bytes);
  // One message into *out. timeout_ms < 0 blocks, 0 only takes what is there. kClosed: the peer
  // closed, or sent more than kLocalMaxMessage.
  Received Receive(std::string* out, int timeout_ms);

 private:
  int fd_ = -1;
};

class LocalListener {
 public:
  LocalListener() = default;
  LocalListener(LocalListener&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) { o.fd_ = -1; }
  LocalListener& operator=(LocalListener&& o) noexcept;
  ~LocalListener();

  // Listens at `path`. A socket file left by a process that died is replaced; one a live process
  // listens on is not (AlreadyExists: another learner with the same id and domain).
  static StatusOr<LocalListener> Listen(const std::string& path);

  // The next connection within timeout_ms (nullopt: none, or one from another user, refused).
  std::optional<LocalConnection> Accept(int timeout_ms);
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

// A message of PubSubType's type in its DDS serialisation, and back. Decode is false for bytes that
// are not one (truncated, or sequences beyond their bounds).
template <typename PubSubType>
std::string Encode(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

template <typename PubSubType>
bool Decode(std::string_view bytes, typename PubSubType::type* message) {
  if (bytes.empty() || bytes.size() > kLocalMaxMessage) return false;
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, message);
  } catch (...) {  // Fast CDR's other exceptions (a bound exceeded) are malformed input too
    return false;
  }
}

}  // namespace btrl::dds
