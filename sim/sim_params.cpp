#include "sim/sim_params.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace pltrack::sim {

void SimParams::declare(std::string name, double value, std::string help) {
  if (SimParam* p = find(name)) {
    p->value = value;
    p->help = std::move(help);
    return;
  }
  params_.push_back({std::move(name), value, std::move(help)});
}

SimParam* SimParams::find(std::string_view name) {
  for (SimParam& p : params_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const SimParam* SimParams::find(std::string_view name) const {
  for (const SimParam& p : params_) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

bool SimParams::has(std::string_view name) const { return find(name) != nullptr; }

void SimParams::set(std::string_view name, double value) {
  SimParam* p = find(name);
  if (!p) {
    std::string known;
    for (const SimParam& q : params_) known += (known.empty() ? "" : ", ") + q.name;
    throw std::invalid_argument("unknown simulation parameter \"" + std::string(name) + "\" (known: " + known + ")");
  }
  if (!std::isfinite(value)) throw std::invalid_argument("parameter " + std::string(name) + " must be finite");
  p->value = value;
}

void SimParams::set(std::string_view name, std::string_view value) {
  const std::string text(value);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw std::invalid_argument("parameter " + std::string(name) + ": \"" + text + "\" is not a number");
  }
  set(name, v);
}

double SimParams::get(std::string_view name) const {
  const SimParam* p = find(name);
  if (!p) throw std::logic_error("simulation parameter " + std::string(name) + " was not declared");
  return p->value;
}

int SimParams::get_int(std::string_view name) const {
  const double v = get(name);
  if (v != std::round(v) || std::fabs(v) > 1e9) {
    throw std::invalid_argument("parameter " + std::string(name) + " must be an integer, got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

}  // namespace pltrack::sim
