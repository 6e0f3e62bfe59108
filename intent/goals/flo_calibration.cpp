#include "intent/goals/flo_calibration.hpp"

#include <cmath>
#include <string>

#include "intent/common/error.hpp"

namespace intent::goals {

std::pair<int, LogisticCalibration> CalibrationTable::for_shots(int positives) const {
  if (shots.empty()) throw Error("", "calibration", "expected at least one entry");
  if (positives < 1) throw Error("", "positives", "expected at least one positive");
  std::size_t best = 0;
  for (std::size_t i = 1; i < shots.size(); ++i)
    if (std::abs(std::log(static_cast<double>(shots[i]) / positives)) <
        std::abs(std::log(static_cast<double>(shots[best]) / positives)))
      best = i;
  return {shots[best], maps[best]};
}

void CalibrationTable::validate() const {
  if (shots.empty()) throw Error("", "calibration.shots", "expected at least one shot count");
  if (maps.size() != shots.size())
    throw Error("", "calibration.scale", "expected one map per shot count (" + std::to_string(shots.size()) + ")");
  for (std::size_t i = 0; i < shots.size(); ++i) {
    if (shots[i] < 1 || (i > 0 && shots[i] <= shots[i - 1]))
      throw Error("", "calibration.shots", "expected ascending shot counts >= 1");
    if (!(maps[i].scale > 0) || !std::isfinite(maps[i].scale) || !std::isfinite(maps[i].offset))
      throw Error("", "calibration.scale", "expected positive finite scales and finite offsets");
  }
}

nlohmann::json CalibrationTable::to_json() const {
  nlohmann::json scale = nlohmann::json::array(), offset = nlohmann::json::array();
  for (const LogisticCalibration& m : maps) scale.push_back(m.scale), offset.push_back(m.offset);
  return {{"shots", shots}, {"scale", scale}, {"offset", offset}};
}

CalibrationTable CalibrationTable::from_json(const JsonField& field) {
  CalibrationTable t;
  const JsonField shots = field.at("shots"), scale = field.at("scale"), offset = field.at("offset");
  const std::size_t n = shots.array_size();
  if (n == 0) shots.fail("at least one shot count");
  scale.expect_array_size(n);
  offset.expect_array_size(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = static_cast<int>(shots.at(i).integer(1, 1 << 20));
    if (!t.shots.empty() && k <= t.shots.back()) shots.at(i).fail("shot counts in ascending order");
    t.shots.push_back(k);
    t.maps.push_back({scale.at(i).number_in(1e-9, 1e9, "a positive scale"), offset.at(i).number()});
  }
  return t;
}

std::pair<CalibrationTable, LogisticCalibration> read_calibration(const JsonField& root) {
  std::pair<CalibrationTable, LogisticCalibration> out;
  if (root.has("calibration")) out.first = CalibrationTable::from_json(root.at("calibration"));
  if (root.has("adapted") && root.at("adapted").has("calibration")) {
    const JsonField map = root.at("adapted").at("calibration");
    out.second = {map.at("scale").number_in(1e-9, 1e9, "a positive scale"), map.at("offset").number()};
  }
  return out;
}

}  // namespace intent::goals
