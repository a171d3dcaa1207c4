// Test helpers: a temporary directory removed with its contents at scope exit, and whole-file
// reads for byte-for-byte "the database is untouched" comparisons.
//
// Thread safety: none needed (test code).
#pragma once

#include <string>

namespace btrl::storage::testing {

class TempDir {
 public:
  TempDir();   // under $TMPDIR (or /tmp), named btrl-test-XXXXXX
  ~TempDir();  // removes the directory tree
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // path() + "/" + name
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// The file's bytes; "" when it does not exist.
std::string ReadFileBytes(const std::string& path);
void WriteFileBytes(const std::string& path, const std::string& bytes);

}  // namespace btrl::storage::testing
