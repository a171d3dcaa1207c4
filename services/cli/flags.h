// Flags: the command line of one btrl subcommand. Each flag is declared with its help text and a
// default; Parse accepts `--name value`, `--name=value` and bare `--name` for booleans, and
// rejects unknown flags, missing values and values that do not convert, naming the flag.
//
// Thread safety: none (a command's own object).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::cli {

class Flags {
 public:
  // Every command gets --help. `synopsis` replaces "<command> [flags]" in the usage's first line
  // (it may span lines, e.g. to list subcommands).
  explicit Flags(std::string command, std::string synopsis = {});

  void String(const std::string& name, std::string* out, std::string help);
  void Int(const std::string& name, int* out, std::string help);
  void Int64(const std::string& name, int64_t* out, std::string help);
  void Double(const std::string& name, double* out, std::string help);
  void Bool(const std::string& name, bool* out, std::string help);

  // argv excludes the program and subcommand names. Positional arguments are collected.
  Status Parse(const std::vector<std::string>& args);
  // Parse for a command's main: nullopt to go on, or the exit code to return at once — 0 after
  // printing the usage for --help, 2 after printing "btrl <command>: error: <what>" for bad flags.
  std::optional<int> ParseCommandLine(const std::vector<std::string>& args);
  bool help_requested() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  // True when the flag appeared on the command line.
  bool Given(const std::string& name) const { return given_.count(name) > 0; }

  std::string Usage() const;

 private:
  enum class Kind { kString, kInt, kInt64, kDouble, kBool };
  struct Spec {
    Kind kind;
    void* out;
    std::string help;
    std::string default_text;
  };
  Status Set(const std::string& name, Spec& spec, const std::string& value);

  std::string command_, synopsis_;
  bool help_ = false;
  std::map<std::string, Spec> specs_;
  std::vector<std::string> order_;
  std::vector<std::string> positional_;
  std::map<std::string, bool> given_;
};

// "0.2,0.1,0.4" -> {0.2, 0.1, 0.4}; names `what` in the error.
StatusOr<std::vector<double>> ParseDoubleList(const std::string& text, const std::string& what);
// "3,1,2" -> {3, 1, 2}: positive ids; an item that is not one is "<what>: '<item>' is not <noun>".
StatusOr<std::vector<int64_t>> ParseIdList(const std::string& text, const std::string& what,
                                           const std::string& noun);

}  // namespace btrl::cli
