#include "intent/common/error.hpp"

#include <utility>

namespace intent {
namespace {

// The length of the valid UTF-8 sequence at text[i] (1-4 bytes; overlong forms and surrogates are not
// valid), or 0 when none starts there.
std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  const std::size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
  const unsigned char second = byte(i + 1);
  if ((c == 0xe0 && second < 0xa0) || (c == 0xed && second > 0x9f) || (c == 0xf0 && second < 0x90) ||
      (c == 0xf4 && second > 0x8f))
    return 0;
  return n;
}

// `message` as text a terminal and Python can show: control characters and bytes that are not UTF-8 (a
// parser quoting a binary file it was given) become \xNN.
std::string printable(const std::string& message) {
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const std::size_t n = utf8_length(message, i);
    const unsigned char c = static_cast<unsigned char>(message[i]);
    if (n == 0 || (n == 1 && (c < 0x20 || c == 0x7f))) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
      ++i;
    } else {
      out.append(message, i, n);
      i += n;
    }
  }
  return out;
}

std::string compose(const std::string& file, const std::string& field, const std::string& message) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!field.empty()) out += "field '" + field + "': ";
  return out + message;
}

}  // namespace

Error::Error(const std::string& message) : Error("", "", message) {}

Error::Error(std::string file, std::string field, const std::string& message)
    : std::runtime_error(compose(file, field, printable(message))),
      file_(std::move(file)),
      field_(std::move(field)),
      message_(printable(message)) {}

}  // namespace intent
