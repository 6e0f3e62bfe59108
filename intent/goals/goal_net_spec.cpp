#include "intent/goals/goal_net_spec.hpp"

#include "intent/common/enum_names.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::goals {

namespace {

// The short names (the CLI's) parse too; the long ones are what files record.
constexpr std::array<EnumName<GoalArchitecture>, 4> kGoalArchitectureNames{{{GoalArchitecture::Convnet, "flo-convnet"},
                                                                            {GoalArchitecture::Cells, "flo-cells"},
                                                                            {GoalArchitecture::Convnet, "convnet"},
                                                                            {GoalArchitecture::Cells, "cells"}}};

constexpr std::array<EnumName<CellHead>, 2> kCellHeadNames{
    {{CellHead::Pooled, "pooled"}, {CellHead::Anchored, "anchored"}}};

}  // namespace

std::string to_string(CellHead head) { return name_of(kCellHeadNames, head); }

CellHead parse_cell_head(const std::string& name, const std::string& field) {
  return value_of(kCellHeadNames, name, field);
}

std::string to_string(GoalArchitecture architecture) { return name_of(kGoalArchitectureNames, architecture); }

GoalArchitecture parse_goal_architecture(const std::string& name, const std::string& field) {
  return value_of(kGoalArchitectureNames, name, field);
}

void check_goal_net_spec(const GoalNetSpec& s) {
  if (s.image_px < 16 || s.image_px > 512) throw Error("", "image_px", "expected an image side in [16, 512]");
  if (s.architecture == GoalArchitecture::Cells && s.image_px != 64)
    throw Error("", "image_px", "the cells architecture takes 64-px images");
  if (s.channels < 1 || s.channels > 1024) throw Error("", "channels", "expected [1, 1024] filters");
  if (s.hidden < 1 || s.hidden > 4096) throw Error("", "hidden", "expected a width in [1, 4096]");
  if (s.architecture != GoalArchitecture::Cells && s.head != CellHead::Pooled)
    throw Error("", "head", "the anchored head reads detections: it needs the cells architecture");
  if (s.architecture == GoalArchitecture::Cells && s.pooled)
    throw Error("", "pooled", "is the convnet's: a cells net's head reads detections");
}

GoalModelRecord goal_model_record(const nlohmann::json& metadata, const std::string& path) {
  const JsonField root(metadata, path, "metadata");
  const JsonField m = root.at("model");
  GoalModelRecord record;
  const std::string architecture = m.at("architecture").string();
  try {
    record.spec.architecture = parse_goal_architecture(architecture, "model.architecture");
  } catch (const Error& e) {
    throw Error(path, e.field(), e.message());
  }
  record.spec.image_px = static_cast<int>(m.at("image_px").integer(16, 512));
  record.spec.channels = static_cast<int>(m.at("channels").integer(1, 1024));
  record.spec.hidden = static_cast<int>(m.at("hidden").integer(1, 4096));
  record.spec.coords = m.at("coords").boolean();
  if (m.has("pooled")) record.spec.pooled = m.at("pooled").boolean();  // absent: keypoints alone (older files)
  if (m.has("head")) {
    try {
      record.spec.head = parse_cell_head(m.at("head").string(), "model.head");
      check_goal_net_spec(record.spec);
    } catch (const Error& e) {
      throw Error(path, "model.head", e.message());
    }
  }
  const JsonField a = root.at("adaptation");
  // Top-level since the one test-step rule (intent/common/test_steps.hpp); under "adaptation" before.
  const JsonField steps = root.has("test_steps") ? root.at("test_steps") : a.at("test_steps");
  record.adaptation.test_steps = static_cast<int>(steps.integer(0, 100));
  record.adaptation.head_only = a.at("head_only").boolean();
  return record;
}

}  // namespace intent::goals
