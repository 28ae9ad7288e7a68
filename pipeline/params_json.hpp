// Parameter files: JSON (parsed and formatted by io/json.hpp) to and from
// Params (named access in tracker/params.hpp).
#pragma once

#include <string>
#include <string_view>

#include "tracker/params.hpp"

namespace pltrack {

// Applies a flat JSON object {"name": number-or-bool, ...}, or the "params"
// member of a `pltrack track` summary. Throws std::invalid_argument naming
// `source` (and the byte offset for malformed JSON).
void apply_params_json(Params& p, std::string_view json, const std::string& source);

// The parameters a run starts from: the preset named (nullptr: the default
// preset, kDefaultPreset), then the parameter file's text `json` (nullptr:
// none). A summary's params block lists what differs from the spec, so a
// summary read back without a named preset starts from the spec (paper):
// the run it came from is reproduced whatever the default preset is.
Params params_from(const char* preset, const std::string* json, const std::string& source);

// All parameters as one JSON object, in table order (summaries; reads back
// with apply_params_json onto the spec's values, Params{} or preset
// "paper", to the same values). Extension parameters at the spec's value are
// left out: a spec run's summary is what it was before they existed.
std::string params_to_json(const Params& p);

}  // namespace pltrack
