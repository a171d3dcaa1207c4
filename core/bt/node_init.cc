#include "core/bt/node_init.h"

#include "core/bt/internal/executor.h"

namespace btrl::bt {

internal::PortAccess NodeInit::Bind(std::string_view port, const ValueType& type, bool write) const {
  return exec_->Bind(node_, port, type, write);
}

const Clock& NodeInit::clock() const { return exec_->clock(); }
const std::string& NodeInit::id() const { return exec_->def(node_).id; }
const std::string& NodeInit::name() const { return exec_->def(node_).name; }
const std::string& NodeInit::path() const { return exec_->def(node_).path; }
int NodeInit::line() const { return exec_->def(node_).line; }
int NodeInit::an_index() const { return exec_->def(node_).an_index; }

}  // namespace btrl::bt
