// WriteTextFile: writes a whole file of the report, replacing it atomically (a temporary file in
// the same directory, then rename), so a reader never sees half a file and a failed report leaves
// the previous version in place.
//
// Errors: kInternal naming the path and the OS error.
// Thread safety: distinct paths may be written concurrently.
#pragma once

#include <string>

#include "core/common/status.h"

namespace btrl::report {

Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace btrl::report
