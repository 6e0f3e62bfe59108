// Inputs the fuzzers (fuzz/, make fuzz) once crashed on, kept in
// fuzz/regressions/<target>/: each goes through its reader again, as the
// fuzz target does it, and must be refused with an intent::Error naming the
// file (each was an input the reader wrongly accepted).

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"
#include "intent/worlds/tabletop.hpp"

namespace intent::worlds {
namespace {

std::vector<std::string> regressions(const std::string& target) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(INTENT_SOURCE_DIR) + "/fuzz/regressions/" + target))
    files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FuzzRegression, SceneWithAZoneCornerBeyondIntIsRefusedNamingTheCorner) {
  const std::vector<std::string> files = regressions("scene");
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    try {
      render_tabletop(scene_from_json(parse_json_text(read_file(file), file), file));
      ADD_FAILURE() << file << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      if (file.find("zone-box") != std::string::npos) {
        EXPECT_NE(std::string(e.what()).find("zones[0].box[2]"), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace intent::worlds
