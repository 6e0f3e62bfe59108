// The familiarity check ranks a picture's embedding distance among held-out
// training images': typical rows pass, far rows are flagged, and a damaged
// record is refused.

#include <gtest/gtest.h>

#include "intent/common/error.hpp"
#include "intent/common/rng.hpp"
#include "intent/goals/familiarity.hpp"

namespace intent::goals {
namespace {

// n rows of d independent N(mean, 1) entries.
std::vector<std::vector<float>> gaussian_rows(int n, int d, double mean, Rng& rng) {
  std::vector<std::vector<float>> rows(static_cast<std::size_t>(n));
  for (auto& row : rows)
    for (int j = 0; j < d; ++j) row.push_back(static_cast<float>(mean + rng.normal()));
  return rows;
}

TEST(Familiarity, TypicalRowsPassAndRowsFarFromTheTrainingImagesAreFlagged) {
  Rng rng(1);
  const Familiarity f = Familiarity::fit(gaussian_rows(400, 16, 0.0, rng), gaussian_rows(400, 16, 0.0, rng));
  ASSERT_EQ(f.reference.size(), 400u);
  ASSERT_EQ(f.bank.size(), 400u);
  EXPECT_TRUE(std::is_sorted(f.reference.begin(), f.reference.end()));
  // Fresh rows of the training distribution: the median's rank is near one half, and nothing warns.
  const FamiliarityCheck typical = f.check(gaussian_rows(5, 16, 0.0, rng));
  EXPECT_GT(typical.confidence, 0.2);
  EXPECT_FALSE(typical.warns()) << typical.text();
  // Shifted by 3 standard deviations in every dimension: beyond every training image.
  const FamiliarityCheck far = f.check(gaussian_rows(5, 16, 3.0, rng));
  EXPECT_EQ(far.confidence, 0.0);
  EXPECT_TRUE(far.warns());
  EXPECT_EQ(std::count(far.familiar.begin(), far.familiar.end(), false), 5);
  EXPECT_NE(far.text().find("do not look like"), std::string::npos) << far.text();
  // One far positive among typical ones: the set is typical, that positive is named but no warning given;
  // two of five are too many.
  std::vector<std::vector<float>> mixed = gaussian_rows(4, 16, 0.0, rng);
  mixed.push_back(gaussian_rows(1, 16, 3.0, rng).front());
  const FamiliarityCheck one = f.check(mixed);
  EXPECT_GE(one.confidence, kUnfamiliarConfidence);
  EXPECT_FALSE(one.warns());
  EXPECT_NE(one.text().find("positive 5 lies"), std::string::npos) << one.text();
  mixed[0] = gaussian_rows(1, 16, 3.0, rng).front();
  EXPECT_TRUE(f.check(mixed).warns());
  EXPECT_NE(f.check(mixed).text().find("positives 1, 5 lie"), std::string::npos) << f.check(mixed).text();
}

TEST(Familiarity, ARoundTripKeepsTheCheckAndDamagedRecordsAreRefused) {
  Rng rng(2);
  const Familiarity f = Familiarity::fit(gaussian_rows(50, 4, 0.0, rng), gaussian_rows(50, 4, 0.0, rng));
  const nlohmann::json j = f.to_json();
  const Familiarity back = Familiarity::from_json(JsonField(j, "prior.pt", "familiarity"));
  const auto rows = gaussian_rows(3, 4, 1.0, rng);
  EXPECT_EQ(back.check(rows).confidence, f.check(rows).confidence);
  for (const char* damage : {"scale", "reference", "mean", "bank"}) {
    nlohmann::json bad = j;
    if (std::string(damage) == "bank") bad["bank"][1] = nlohmann::json::array({1.0});
    if (std::string(damage) == "scale") bad["scale"][0] = 0.0;
    if (std::string(damage) == "reference") std::swap(bad["reference"][0], bad["reference"][1]);
    if (std::string(damage) == "mean") bad["mean"] = nlohmann::json::array();
    try {
      Familiarity::from_json(JsonField(bad, "prior.pt", "familiarity"));
      ADD_FAILURE() << damage;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("familiarity.") + damage), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(f.check({{1.0f, 2.0f}}), Error) << "a row of another length";
}

}  // namespace
}  // namespace intent::goals
