#include "services/cli/flags.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace btrl::cli {
namespace {

bool ParseInt64(const std::string& s, int64_t* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || *end != '\0') return false;
  *out = v;
  return true;
}

}  // namespace

Flags::Flags(std::string command, std::string synopsis)
    : command_(std::move(command)), synopsis_(std::move(synopsis)) {
  Bool("help", &help_, "print this help");
}

std::optional<int> Flags::ParseCommandLine(const std::vector<std::string>& args) {
  if (Status s = Parse(args); !s.ok()) {
    std::fprintf(stderr, "btrl %s: error: %s\n", command_.c_str(), s.message().c_str());
    return 2;
  }
  if (help_) {
    std::fputs(Usage().c_str(), stdout);
    return 0;
  }
  return std::nullopt;
}

void Flags::String(const std::string& name, std::string* out, std::string help) {
  specs_[name] = {Kind::kString, out, std::move(help), *out};
  order_.push_back(name);
}
void Flags::Int(const std::string& name, int* out, std::string help) {
  specs_[name] = {Kind::kInt, out, std::move(help), std::to_string(*out)};
  order_.push_back(name);
}
void Flags::Int64(const std::string& name, int64_t* out, std::string help) {
  specs_[name] = {Kind::kInt64, out, std::move(help), std::to_string(*out)};
  order_.push_back(name);
}
void Flags::Double(const std::string& name, double* out, std::string help) {
  std::ostringstream os;
  os << *out;
  specs_[name] = {Kind::kDouble, out, std::move(help), os.str()};
  order_.push_back(name);
}
void Flags::Bool(const std::string& name, bool* out, std::string help) {
  specs_[name] = {Kind::kBool, out, std::move(help), *out ? "true" : "false"};
  order_.push_back(name);
}

Status Flags::Set(const std::string& name, Spec& spec, const std::string& value) {
  auto bad = [&](const char* expected) {
    return InvalidArgumentError("--" + name + ": expected " + expected + ", got '" + value + "'");
  };
  switch (spec.kind) {
    case Kind::kString:
      *static_cast<std::string*>(spec.out) = value;
      break;
    case Kind::kInt: {
      int64_t v;
      if (!ParseInt64(value, &v) || v < INT32_MIN || v > INT32_MAX) return bad("an integer");
      *static_cast<int*>(spec.out) = static_cast<int>(v);
      break;
    }
    case Kind::kInt64: {
      int64_t v;
      if (!ParseInt64(value, &v)) return bad("an integer");
      *static_cast<int64_t*>(spec.out) = v;
      break;
    }
    case Kind::kDouble: {
      double v;
      if (!ParseDouble(value, &v) || !std::isfinite(v)) return bad("a finite number");
      *static_cast<double*>(spec.out) = v;
      break;
    }
    case Kind::kBool:
      if (value == "true" || value == "1") {
        *static_cast<bool*>(spec.out) = true;
      } else if (value == "false" || value == "0") {
        *static_cast<bool*>(spec.out) = false;
      } else {
        return bad("true or false");
      }
      break;
  }
  given_[name] = true;
  return Status::Ok();
}

Status Flags::Parse(const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool has_value = false;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    auto it = specs_.find(name);
    if (it == specs_.end()) {
      return InvalidArgumentError("unknown flag --" + name + " for `btrl " + command_ +
                                  "` (see `btrl " + command_ + " --help`)");
    }
    if (!has_value) {
      if (it->second.kind == Kind::kBool) {
        value = "true";
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        return InvalidArgumentError("--" + name + " needs a value");
      }
    }
    BTRL_RETURN_IF_ERROR(Set(name, it->second, value));
  }
  return Status::Ok();
}

std::string Flags::Usage() const {
  std::ostringstream os;
  os << "usage: btrl " << (synopsis_.empty() ? command_ + " [flags]" : synopsis_) << "\n";
  std::vector<std::string> names = order_;
  std::rotate(names.begin(), names.begin() + 1, names.end());  // --help (registered first) last
  for (const std::string& name : names) {
    const Spec& s = specs_.at(name);
    os << "  --" << name;
    if (s.kind != Kind::kBool) os << " VALUE";
    os << "\n      " << s.help;
    if (!s.default_text.empty() && s.kind != Kind::kBool) os << " (default: " << s.default_text << ")";
    os << "\n";
  }
  return os.str();
}

StatusOr<std::vector<double>> ParseDoubleList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::string item;
  std::istringstream is(text);
  while (std::getline(is, item, ',')) {
    double v;
    if (!ParseDouble(item, &v) || !std::isfinite(v)) {
      return InvalidArgumentError(what + ": '" + item + "' is not a finite number");
    }
    out.push_back(v);
  }
  if (out.empty()) return InvalidArgumentError(what + " is empty");
  return out;
}

StatusOr<std::vector<int64_t>> ParseIdList(const std::string& text, const std::string& what,
                                           const std::string& noun) {
  auto bad = [&](const std::string& item) { return InvalidArgumentError(what + ": '" + item + "' is not " + noun); };
  if (text.empty() || text.back() == ',') return bad("");  // getline drops a last empty item
  std::vector<int64_t> out;
  std::string item;
  std::istringstream is(text);
  while (std::getline(is, item, ',')) {
    int64_t v;
    if (!ParseInt64(item, &v) || v <= 0) return bad(item);
    out.push_back(v);
  }
  return out;
}

}  // namespace btrl::cli
