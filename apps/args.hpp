// A tiny command-line parser: commands take the options they know, and
// whatever is left over is an error (unknown options never pass silently).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pltrack::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}

  // "--name VALUE" or "--name=VALUE"; the last one wins. Removes it.
  std::optional<std::string> value(std::string_view name) {
    std::optional<std::string> out;
    for (std::size_t i = 0; i < args_.size();) {
      if (args_[i] == name) {
        if (i + 1 >= args_.size()) throw UsageError(std::string(name) + " needs a value");
        out = args_[i + 1];
        args_.erase(args_.begin() + static_cast<long>(i), args_.begin() + static_cast<long>(i) + 2);
      } else if (args_[i].size() > name.size() && args_[i].compare(0, name.size(), name) == 0 &&
                 args_[i][name.size()] == '=') {
        out = args_[i].substr(name.size() + 1);
        args_.erase(args_.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
    return out;
  }

  // Every occurrence of a repeatable option, in order.
  std::vector<std::string> values(std::string_view name) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < args_.size();) {
      if (args_[i] == name) {
        if (i + 1 >= args_.size()) throw UsageError(std::string(name) + " needs a value");
        out.push_back(args_[i + 1]);
        args_.erase(args_.begin() + static_cast<long>(i), args_.begin() + static_cast<long>(i) + 2);
      } else if (args_[i].size() > name.size() && args_[i].compare(0, name.size(), name) == 0 &&
                 args_[i][name.size()] == '=') {
        out.push_back(args_[i].substr(name.size() + 1));
        args_.erase(args_.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
    return out;
  }

  bool flag(std::string_view name) {
    bool found = false;
    for (std::size_t i = 0; i < args_.size();) {
      if (args_[i] == name) {
        found = true;
        args_.erase(args_.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
    return found;
  }

  // Call last: the positional arguments; any option left is unknown.
  std::vector<std::string> positionals(std::size_t min_count, std::size_t max_count) {
    for (const auto& a : args_) {
      if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    }
    if (args_.size() < min_count || args_.size() > max_count) {
      throw UsageError("expected " + (min_count == max_count ? std::to_string(min_count)
                                                             : std::to_string(min_count) + ".." + std::to_string(max_count)) +
                       " positional argument(s), got " + std::to_string(args_.size()));
    }
    return args_;
  }

 private:
  std::vector<std::string> args_;
};

}  // namespace pltrack::cli
