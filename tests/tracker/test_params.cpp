#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "pipeline/params_json.hpp"
#include "tracker/params.hpp"

namespace pltrack {
namespace {

TEST(Params, DefaultsAreTheSpecs) {
  const Params p;
  EXPECT_EQ(p.refractory_same_us, 8000);
  EXPECT_EQ(p.refractory_opposite_us, 1000);
  EXPECT_EQ(p.refit_interval_us, 5000);
  EXPECT_EQ(p.check_interval_us, 20000);
  EXPECT_DOUBLE_EQ(p.line_add_distance_px, 1.8);
  EXPECT_TRUE(p.hibernation);
  EXPECT_NO_THROW(p.validate());
}

TEST(Params, SetByNameParsesEveryType) {
  Params p;
  set_param(p, "refractory_same_us", "9000");
  set_param(p, "line_add_distance_px", "2.5");
  set_param(p, "hibernation", "false");
  set_param(p, "chain_min_events", "8");
  EXPECT_EQ(p.refractory_same_us, 9000);
  EXPECT_DOUBLE_EQ(p.line_add_distance_px, 2.5);
  EXPECT_FALSE(p.hibernation);
  EXPECT_EQ(p.chain_min_events, 8);
}

TEST(Params, UnknownNameAndBadValueAreErrors) {
  Params p;
  EXPECT_THROW(set_param(p, "no_such_param", "1"), std::invalid_argument);
  EXPECT_THROW(set_param(p, "refractory_same_us", "8.5"), std::invalid_argument);
  EXPECT_THROW(set_param(p, "hibernation", "maybe"), std::invalid_argument);
  EXPECT_THROW(set_param(p, "line_add_distance_px", "nan"), std::invalid_argument);
}

TEST(Params, JsonFileAppliesAndRejectsUnknownNames) {
  Params p;
  apply_params_json(p, R"({"line_reach_px": 12, "hibernation": false})", "test.json");
  EXPECT_DOUBLE_EQ(p.line_reach_px, 12);
  EXPECT_FALSE(p.hibernation);
  EXPECT_THROW(apply_params_json(p, R"({"line_reach": 12})", "test.json"), std::invalid_argument);
  EXPECT_THROW(apply_params_json(p, R"({"line_reach_px": 12)", "test.json"), std::invalid_argument);
  EXPECT_THROW(apply_params_json(p, R"([1])", "test.json"), std::invalid_argument);
}

TEST(Params, JsonRoundTripsThroughItsOwnOutput) {
  Params p;
  p.line_merge_angle_deg = 7.25;
  p.hibernation = false;
  Params q;
  apply_params_json(q, params_to_json(p), "roundtrip");
  EXPECT_EQ(params_to_json(p), params_to_json(q));
}

TEST(Params, JsonErrorsNameTheFileAndByteOrMember) {
  Params p;
  try {
    apply_params_json(p, "{\"line_reach_px\": 12,, }", "my.json");
    FAIL() << "malformed JSON accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("my.json: byte 21"), std::string::npos) << e.what();
  }
  try {
    apply_params_json(p, R"({"line_reach_px": "12"})", "my.json");
    FAIL() << "a string value accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line_reach_px"), std::string::npos) << e.what();
  }
}

TEST(Params, SummaryParamsBlockReadsBackAsAParameterFile) {
  Params p;
  p.line_reach_px = 8.5;
  p.refit_interval_us = 4000;
  p.check_interval_us = 16000;
  const std::string summary = R"({"input": "x.txt", "events": 10, "params": )" + params_to_json(p) + R"(, "wall_s": 0.5})";
  Params q;
  apply_params_json(q, summary, "summary.json");
  EXPECT_EQ(params_to_json(p), params_to_json(q));
}

TEST(Params, PaperPresetIsTheSpecAndRobustChangesOnlyWhatItDocuments) {
  EXPECT_EQ(params_to_json(preset_params("paper")), params_to_json(Params{}));
  const Params r = preset_params("robust");
  EXPECT_NO_THROW(r.validate());
  const auto spec = list_params(Params{});
  const auto rob = list_params(r);
  ASSERT_EQ(spec.size(), rob.size());
  std::string differ;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    if (spec[i].value != rob[i].value) differ += spec[i].name + " ";
  }
  // docs/algorithm.md, "Presets", lists exactly these.
  EXPECT_EQ(differ,
            "neighbourhood_max_age_us id_handover handover_scene_motion handover_scene_age_us birth_join_distance_px "
            "birth_join_min_dv_px_s motion_rotation motion_acceleration motion_min_t motion_reanchor_px stall_share line_merge_evidence_px init_min_occupancy bridge_crossings "
            "centre_correction clutter_max_flank hibernation_scene_density hibernated_max_flank ");
  EXPECT_THROW(preset_params("no-such-preset"), std::invalid_argument);
}

TEST(Params, SummaryLeavesOutExtensionsAtTheSpecsValueAndReadsBack) {
  // A spec run writes the summary it wrote before the extensions existed.
  EXPECT_EQ(params_to_json(Params{}).find("handover"), std::string::npos);
  const Params r = preset_params("robust");
  const std::string j = params_to_json(r);
  EXPECT_NE(j.find("\"id_handover\": true"), std::string::npos) << j;
  Params q;
  apply_params_json(q, j, "robust.json");
  EXPECT_EQ(params_to_json(q), j);
  EXPECT_TRUE(q.id_handover);
}

TEST(Params, EveryParameterIsRangeChecked) {
  // A value outside each parameter's range is rejected by name.
  for (const auto& [name, bad] : std::vector<std::pair<std::string, std::string>>{
           {"line_add_distance_px", "-3"}, {"line_add_distance_px", "0"}, {"cluster_add_distance_px", "-1"},
           {"refractory_same_us", "-1"}, {"neighbourhood_size", "33"}, {"neighbourhood_min_count", "25"},
           {"line_merge_angle_deg", "91"}, {"hibernation_density", "-0.1"}, {"bin_px", "0"},
           {"chain_min_events", "11"}, {"max_hibernation_us", "-5"}, {"degenerate_normal_xy", "2"}}) {
    Params p;
    set_param(p, name, bad);
    try {
      p.validate();
      ADD_FAILURE() << name << " = " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  Params defaults;
  EXPECT_NO_THROW(defaults.validate());
  for (const ParamInfo& i : list_params(defaults)) {
    if (i.name != "hibernation" && i.name != "flush_final_check" && i.name != "output_initializing" &&
        i.name != "id_handover" && i.name != "motion_rotation" && i.name != "motion_acceleration" &&
        i.name != "bridge_crossings" && i.name != "handover_scene_motion" &&
        i.name != "centre_correction") {  // the switches: true or false
      EXPECT_FALSE(i.range.empty()) << i.name << " has no range";
    }
  }
}

TEST(Params, ValidateRejectsCheckNotMultipleOfRefit) {
  Params p;
  p.check_interval_us = 12000;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pltrack
