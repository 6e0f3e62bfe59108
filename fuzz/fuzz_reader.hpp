#pragma once
// The shape every fuzz target shares: the bytes are one file's contents, a
// reader either accepts them or throws intent::Error. Anything else escaping
// (another exception type), a sanitizer report, a leak or a hang is a bug,
// and libFuzzer reports it as a crash.

#include <cstddef>
#include <cstdint>
#include <string>

#include "intent/common/error.hpp"
#include "intent/common/json_reader.hpp"

namespace intent::fuzz {

constexpr const char* kFileName = "fuzz-input";

/// Calls `read(text)` on the bytes; intent::Error is the accepted failure.
template <typename Reader>
int read_text(const std::uint8_t* data, std::size_t size, Reader&& read) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    read(text);
  } catch (const Error&) {
  }
  return 0;
}

/// Parses the bytes as the JSON file readers do, then calls `read(document)`.
template <typename Reader>
int read_json(const std::uint8_t* data, std::size_t size, Reader&& read) {
  return read_text(data, size, [&](const std::string& text) { read(parse_json_text(text, kFileName)); });
}

}  // namespace intent::fuzz
