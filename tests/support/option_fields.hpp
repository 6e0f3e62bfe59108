#pragma once
// The check every options struct's validate() gets: a value out of range in one field is refused with an
// intent::Error naming that field, and nothing else; and the library entry that takes the options
// refuses them the same way.

#include <string>

#include <gtest/gtest.h>

#include "intent/common/error.hpp"

namespace intent::testing {

/// call() must throw an intent::Error naming `field`; `what` says what it should not have done.
template <class Call>
void expect_refused_naming(Call call, const std::string& field, const std::string& what) {
  try {
    call();
    ADD_FAILURE() << what;
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

/// `options` (valid before `spoil` ran on it) must fail validate() naming `field`.
template <class Options, class Spoil>
void expect_field_refused(Options options, Spoil spoil, const std::string& field) {
  EXPECT_NO_THROW(options.validate()) << "the options must be valid before " << field << " is spoilt";
  spoil(options);
  expect_refused_naming([&] { options.validate(); }, field, "validate() accepted a bad " + field);
}

}  // namespace intent::testing
