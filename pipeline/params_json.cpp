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

Params params_from(const char* preset, const std::string* json, const std::string& source) {
  const bool summary = json && io::has_params_member(*json);
  Params p = preset ? preset_params(preset) : summary ? Params{} : preset_params(kDefaultPreset);
  if (json) apply_params_json(p, *json, source);
  return p;
}

std::string params_to_json(const Params& p) {
  io::JsonObject j;
  for (const ParamInfo& i : list_params(p)) {
    if (!i.spec_default) j.raw(i.name, i.value);
  }
  return j.str();
}

}  // namespace pltrack
