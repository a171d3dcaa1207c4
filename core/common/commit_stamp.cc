#include "core/common/commit_stamp.h"

namespace btrl {
namespace {

constexpr std::string_view kPrefix = "# recorded by btrl at commit ";

}  // namespace

std::string CommitStampLine(std::string_view rev) {
  return std::string(kPrefix) + std::string(rev) + "\n";
}

std::string StampedCommit(std::string_view text) {
  if (text.substr(0, kPrefix.size()) != kPrefix) return "";
  const size_t end = text.find('\n');
  std::string_view rev = text.substr(kPrefix.size(), end == std::string_view::npos ? std::string_view::npos
                                                                                    : end - kPrefix.size());
  while (!rev.empty() && (rev.back() == ' ' || rev.back() == '\r')) rev.remove_suffix(1);
  return std::string(rev);
}

std::string_view WithoutCommitStamp(std::string_view text) {
  if (text.substr(0, kPrefix.size()) != kPrefix) return text;
  const size_t end = text.find('\n');
  return end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
}

}  // namespace btrl
