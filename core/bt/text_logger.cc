#include "core/bt/text_logger.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace btrl::bt {

TextLogger::TextLogger(const Tree& tree, std::ostream& out, int64_t clock_origin_micros)
    : tree_(tree), out_(out), origin_(clock_origin_micros) {}

void TextLogger::OnStatusChange(const StatusChange& change) {
  if (origin_ < 0) origin_ = change.micros;
  const Tree::NodeInfo node = tree_.node(change.uid - 1);
  char line[96];
  const int n = std::snprintf(line, sizeof(line), "[%.3f]: ",
                              static_cast<double>(change.micros - origin_) * 1e-6);
  out_.write(line, std::max(0, std::min(n, static_cast<int>(sizeof(line)) - 1)));
  out_ << node.name;
  constexpr size_t kWidth = 25;
  if (node.name.size() < kWidth) out_ << std::string(kWidth - node.name.size(), ' ');
  out_ << ' ' << NodeStatusName(change.previous) << " -> " << NodeStatusName(change.status)
       << '\n';
  ++transitions_;
}

}  // namespace btrl::bt
