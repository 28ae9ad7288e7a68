// Named numeric parameters of a scenario (--set name=value), with defaults
// and one line of help each.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pltrack::sim {

struct SimParam {
  std::string name;
  double value = 0;
  std::string help;
};

class SimParams {
 public:
  void declare(std::string name, double value, std::string help);
  // Throws std::invalid_argument for an unknown name (listing the known
  // ones) or a value that is not a finite number.
  void set(std::string_view name, std::string_view value);
  void set(std::string_view name, double value);
  // Throws std::logic_error for a name that was never declared.
  double get(std::string_view name) const;
  int get_int(std::string_view name) const;  // rounds; throws std::invalid_argument if not an integer
  bool has(std::string_view name) const;
  const std::vector<SimParam>& all() const { return params_; }

 private:
  SimParam* find(std::string_view name);
  const SimParam* find(std::string_view name) const;
  std::vector<SimParam> params_;
};

}  // namespace pltrack::sim
