#pragma once
// Errors at the Python boundary. Library errors name the library's parameter
// (`max_iterations`, `time_s`, `grid`); a binding that takes it under another
// keyword (`steps`, `time`, `size`) says the keyword, so a Python caller reads
// the name they passed.

#include <initializer_list>

#include "intent/common/error.hpp"

namespace intent::python {

struct Keyword {
  const char* parameter;  // the library's name
  const char* keyword;    // the binding's
};

/// body(); an intent::Error it throws about an argument (no file) whose field
/// is one of `keywords`' parameters comes back naming that keyword.
template <class Body>
decltype(auto) with_keywords(std::initializer_list<Keyword> keywords, Body&& body) {
  try {
    return body();
  } catch (const Error& e) {
    if (e.file().empty())
      for (const Keyword& k : keywords)
        if (e.field() == k.parameter) throw Error("", k.keyword, e.message());
    throw;
  }
}

}  // namespace intent::python
