#pragma once
// The one error type of intent.

#include <stdexcept>
#include <string>

namespace intent {

/// Thrown for bad input (a file, an argument, a value) and for failed I/O.
/// Carries where the problem is and what was expected, so that the CLI can print
/// it as one line and exit 2. Expected outcomes (no path found in time, an
/// optimiser that stopped on its iteration limit) are return values, never this.
///
/// what() reads "<file>: <field>: <message>", omitting the parts that are empty.
/// The message is kept printable on one line: control characters and bytes that
/// are not UTF-8 (a parser quoting a binary file) are written as `\xNN`.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  /// `file` may be empty (an argument, not a file); `field` may be empty (the
  /// whole file). `message` says what was found and what was expected.
  Error(std::string file, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  /// What was found and expected, without the file and field.
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::string field_;
  std::string message_;
};

}  // namespace intent
