#pragma once
// The check every options struct's validate() gets: a value out of range in one field is refused with an
// intent::Error naming that field, and nothing else.

#include <string>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"

namespace intent::testing {

/// `options` (valid before `spoil` ran on it) must fail validate() naming `field`.
template <class Options, class Spoil>
void expect_field_refused(Options options, Spoil spoil, const std::string& field) {
  EXPECT_NO_THROW(options.validate()) << "the options must be valid before " << field << " is spoilt";
  spoil(options);
  try {
    options.validate();
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

}  // namespace intent::testing
