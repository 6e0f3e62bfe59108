#pragma once
// One table per enum drives both directions, as Ceres generates XToString and
// StringToX from one list: the name of a value (the first the table gives it),
// and the value of a name, with an error that lists every name.

#include <array>
#include <cstddef>
#include <string>

#include "intent/common/error.hpp"

namespace intent {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

/// The first name `table` gives `value`; "" for a value it lacks (a table
/// that misses one of its enum's values is a bug its tests catch).
template <class Enum, std::size_t N>
std::string name_of(const std::array<EnumName<Enum>, N>& table, Enum value) {
  for (const EnumName<Enum>& entry : table)
    if (entry.value == value) return entry.name;
  return "";
}

/// The value `table` names `name`. Throws intent::Error with field `field`,
/// listing the table's names, for any other name.
template <class Enum, std::size_t N>
Enum value_of(const std::array<EnumName<Enum>, N>& table, const std::string& name, const std::string& field) {
  std::string known;
  for (const EnumName<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  }
  throw Error("", field, "expected one of " + known + "; got \"" + name + "\"");
}

}  // namespace intent
