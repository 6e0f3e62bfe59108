// One table per enum: a value's name is the first the table gives it, every
// name parses back, and any other name is refused naming the field and
// listing the names a user may give.

#include <array>

#include <gtest/gtest.h>

#include "intent/common/enum_names.hpp"

namespace intent {
namespace {

enum class Colour { Red, Green };
constexpr std::array<EnumName<Colour>, 3> kColourNames{
    {{Colour::Red, "red"}, {Colour::Green, "green"}, {Colour::Red, "crimson"}}};

TEST(EnumNames, NamesParseBackAndTheFirstNameIsTheValuesName) {
  EXPECT_EQ(name_of(kColourNames, Colour::Red), "red");
  EXPECT_EQ(name_of(kColourNames, Colour::Green), "green");
  for (const EnumName<Colour>& entry : kColourNames)
    EXPECT_EQ(value_of(kColourNames, entry.name, "colour"), entry.value) << entry.name;
}

TEST(EnumNames, AnotherNameIsRefusedNamingTheFieldAndListingTheNames) {
  try {
    value_of(kColourNames, "blue", "colour");
    FAIL() << "blue parsed";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "colour");
    EXPECT_EQ(e.message(), "expected one of red, green, crimson; got \"blue\"");
  }
  EXPECT_THROW(value_of(kColourNames, "Red", "colour"), Error);  // names are exact
}

}  // namespace
}  // namespace intent
