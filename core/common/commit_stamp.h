// The commit stamp of a recorded sweep: the line the scheduler (and `btrl train --db`) puts before
// the config text it stores, "# recorded by btrl at commit <rev>", so a report can name the code
// that produced its numbers (schema version 1 has no column for it). A comment line, so the
// stored text still parses as the config; `btrl query config` prints the text without it, so it
// still compares equal to the file that was launched.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>

namespace btrl {

// "# recorded by btrl at commit <rev>\n".
std::string CommitStampLine(std::string_view rev);
// The rev of a stamp line at the very start of `text`; "" without one.
std::string StampedCommit(std::string_view text);
// `text` without a stamp line at its start: the config text as launched.
std::string_view WithoutCommitStamp(std::string_view text);

}  // namespace btrl
