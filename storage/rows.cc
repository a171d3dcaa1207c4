#include "storage/rows.h"

namespace btrl::storage {

std::string_view ContextSetKindName(ContextSetKind k) {
  return k == ContextSetKind::kTraining ? "training" : "validation";
}

}  // namespace btrl::storage
