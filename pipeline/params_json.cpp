#include "pipeline/params_json.hpp"

#include <stdexcept>

#include "io/json.hpp"

namespace pltrack {

void apply_params_json(Params& p, std::string_view json, const std::string& source) {
  for (const io::JsonMember& m : io::read_flat_json_object(json, source)) {
    try {
      set_param(p, m.name, m.value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
  }
}

std::string params_to_json(const Params& p) {
  io::JsonObject j;
  for (const ParamInfo& i : list_params(p)) {
    if (!i.spec_default) j.raw(i.name, i.value);
  }
  return j.str();
}

}  // namespace pltrack
