// What build a process is: the source commit it was compiled from, recorded with every sweep
// (scheduler/records/sweep_records.h) so a report can say which code produced its numbers.
//
// Thread safety: a constant.
#pragma once

namespace btrl {

// "0123456789ab" (12 hex digits of the git commit), with "-dirty" when tracked files had
// uncommitted changes at build time; "unknown" when built outside a git checkout.
const char* BuildCommit();

}  // namespace btrl
