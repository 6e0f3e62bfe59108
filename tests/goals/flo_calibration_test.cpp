// A FLO prior's calibration table: the entry a model adapted to K positives
// takes, and a record that is refused, naming its field, when malformed.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/goals/flo_calibration.hpp"

namespace intent::goals {
namespace {

TEST(CalibrationTable, AModelAdaptedToKPositivesTakesTheEntryNearestInLogK) {
  const CalibrationTable table{{1, 5, 10}, {{0.2, 1.0}, {0.7, 0.0}, {0.8, -0.5}}};
  EXPECT_EQ(table.for_shots(1).first, 1);
  EXPECT_EQ(table.for_shots(2).first, 1);  // |log 2| < |log 2.5|
  EXPECT_EQ(table.for_shots(3).first, 5);  // |log 3| > |log (5/3)|
  EXPECT_EQ(table.for_shots(7).first, 5);  // |log (7/5)| < |log (10/7)|
  EXPECT_EQ(table.for_shots(40).first, 10);
  EXPECT_DOUBLE_EQ(table.for_shots(1).second(2.0), 0.2 * 2.0 + 1.0);
  EXPECT_THROW(table.for_shots(0), Error);
  EXPECT_THROW(CalibrationTable{}.for_shots(1), Error);
}

TEST(CalibrationTable, RoundTripsAndRefusesMalformedRecordsNamingTheField) {
  const CalibrationTable table{{1, 5}, {{0.2, 1.0}, {0.7, -0.25}}};
  const nlohmann::json j = table.to_json();
  const CalibrationTable back = CalibrationTable::from_json(JsonField(j, "m.pt", "calibration"));
  EXPECT_EQ(back.shots, table.shots);
  EXPECT_DOUBLE_EQ(back.maps[1].offset, -0.25);
  for (const auto& [bad, field] : std::vector<std::pair<nlohmann::json, std::string>>{
           {{{"shots", {5, 1}}, {"scale", {1, 1}}, {"offset", {0, 0}}}, "calibration.shots[1]"},
           {{{"shots", {1}}, {"scale", {-1}}, {"offset", {0}}}, "calibration.scale[0]"},
           {{{"shots", {1, 5}}, {"scale", {1}}, {"offset", {0, 0}}}, "calibration.scale"},
           {{{"shots", nlohmann::json::array()},
             {"scale", nlohmann::json::array()},
             {"offset", nlohmann::json::array()}},
            "calibration.shots"},
           {{{"shots", {1}}, {"scale", {1}}}, "calibration.offset"}}) {
    try {
      CalibrationTable::from_json(JsonField(bad, "m.pt", "calibration"));
      ADD_FAILURE() << bad.dump();
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), "m.pt");
      EXPECT_EQ(e.field(), field) << bad.dump() << ": " << e.what();
    }
  }
  CalibrationTable uneven{{1, 5}, {{1.0, 0.0}}};
  EXPECT_THROW(uneven.validate(), Error);
  EXPECT_THROW((CalibrationTable{{1}, {{0.0, 0.0}}}.validate()), Error);
}

}  // namespace
}  // namespace intent::goals
