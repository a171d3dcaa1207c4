#include "services/common/local_channel.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

namespace btrl::dds {
namespace {

// FNV-1a, 64 bits: a learner id of up to 64 characters in a socket name that fits sun_path.
uint64_t Fnv1a(std::string_view s) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

StatusOr<sockaddr_un> Address(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (path.size() >= sizeof(a.sun_path)) return InvalidArgumentError("socket path too long: " + path);
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return a;
}

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

bool LocalChannelAllowed(const DdsOptions& options) {
  return options.participant_profile == "btrl_local" && WithSecurityFromEnvironment(options).security_dir.empty();
}

StatusOr<std::string> LocalChannelPath(int domain_id, std::string_view learner_id) {
  const std::string dir = "/tmp/btrl-" + std::to_string(getuid());
  if (mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) return UnavailableError(Errno("cannot create " + dir));
  struct stat st {};
  if (lstat(dir.c_str(), &st) != 0) return UnavailableError(Errno("cannot stat " + dir));
  if (!S_ISDIR(st.st_mode) || st.st_uid != getuid() || (st.st_mode & 077) != 0) {
    return FailedPreconditionError(dir + " is not a directory of this user's alone (mode 0700): not used");
  }
  char name[64];
  std::snprintf(name, sizeof name, "/d%d-%016llx.sock", domain_id, static_cast<unsigned long long>(Fnv1a(learner_id)));
  return dir + name;
}

LocalConnection& LocalConnection::operator=(LocalConnection&& o) noexcept {
  if (this != &o) {
    Close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void LocalConnection::Close() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

StatusOr<LocalConnection> LocalConnection::Connect(const std::string& path) {
  BTRL_ASSIGN_OR_RETURN(sockaddr_un a, Address(path));
  LocalConnection c(socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0));
  if (!c.open()) return UnavailableError(Errno("socket"));
  if (connect(c.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    return UnavailableError(Errno("cannot connect to " + path));
  }
  return c;
}

bool LocalConnection::Send(std::string_view bytes) {
  if (fd_ < 0 || bytes.empty() || bytes.size() > kLocalMaxMessage) return false;
  for (;;) {
    const ssize_t n = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n == static_cast<ssize_t>(bytes.size())) return true;
    if (n < 0 && errno == EINTR) continue;
    return false;
  }
}

LocalConnection::Received LocalConnection::Receive(std::string* out, int timeout_ms) {
  if (fd_ < 0) return Received::kClosed;
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int r = poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return Received::kClosed;
    if (r == 0) return Received::kTimeout;
    break;
  }
  // One byte more than the largest message: a longer one is truncated and refused. The buffer is
  // the thread's, allocated once, so a message costs a copy of its own size, not of the bound.
  thread_local std::string buffer(kLocalMaxMessage + 1, '\0');
  for (;;) {
    const ssize_t n = recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      out->clear();
      return Received::kTimeout;
    }
    if (n <= 0 || static_cast<size_t>(n) > kLocalMaxMessage) {
      out->clear();
      return Received::kClosed;
    }
    out->assign(buffer.data(), static_cast<size_t>(n));
    return Received::kMessage;
  }
}

LocalListener& LocalListener::operator=(LocalListener&& o) noexcept {
  if (this != &o) {
    this->~LocalListener();
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

LocalListener::~LocalListener() {
  if (fd_ < 0) return;
  close(fd_);
  fd_ = -1;
  unlink(path_.c_str());
}

StatusOr<LocalListener> LocalListener::Listen(const std::string& path) {
  BTRL_ASSIGN_OR_RETURN(sockaddr_un a, Address(path));
  if (LocalConnection::Connect(path).ok()) {
    return AlreadyExistsError("a live process listens on " + path + " (another learner with this id on this domain?)");
  }
  unlink(path.c_str());  // a socket file a dead process left
  LocalListener l;
  l.fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (l.fd_ < 0) return UnavailableError(Errno("socket"));
  if (bind(l.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) return UnavailableError(Errno("cannot bind " + path));
  l.path_ = path;  // from here the destructor removes the file
  if (chmod(path.c_str(), 0600) != 0 || listen(l.fd_, 64) != 0) return UnavailableError(Errno("cannot listen on " + path));
  return l;
}

std::optional<LocalConnection> LocalListener::Accept(int timeout_ms) {
  if (fd_ < 0) return std::nullopt;
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
  LocalConnection c(accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC));
  if (!c.open()) return std::nullopt;
  ucred cred{};
  socklen_t len = sizeof cred;
  if (getsockopt(c.fd(), SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0 || cred.uid != getuid()) return std::nullopt;
  return c;
}

}  // namespace btrl::dds
