#pragma once
// Validating access to JSON documents: every failure names the file, the field
// (as a dotted path such as "trajectories[3].states") and what was expected.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace intent {

/// A read-only view of one value inside a parsed JSON document, with the path
/// that led to it. Cheap to copy; refers to the document, which must outlive it.
/// Every accessor throws intent::Error naming file and field when the value is
/// missing or of the wrong type or range.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string file, std::string path);

  /// Required member `key` of this object.
  JsonField at(const std::string& key) const;
  /// Element `i` of this array.
  JsonField at(std::size_t i) const;
  /// True when this is an object with member `key` that is not null.
  bool has(const std::string& key) const;

  /// Number of elements; throws unless this is an array.
  std::size_t array_size() const;
  /// Throws unless this is an array of exactly `n` elements.
  void expect_array_size(std::size_t n) const;

  /// A finite number.
  double number() const;
  /// A finite number in [lo, hi]; `what` describes the range in the message
  /// when the default ("a number in [lo, hi]") would not say enough.
  double number_in(double lo, double hi, const std::string& what = "") const;
  /// An integer in [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  /// An integer in [0, 2^64 - 1] (a seed: writers store every 64-bit value).
  std::uint64_t unsigned_integer() const;
  std::string string() const;
  bool boolean() const;
  /// An array of finite numbers; of exactly `n` when n >= 0.
  std::vector<double> numbers(long n = -1) const;
  /// An array of integers in [lo, hi]; of exactly `n` when n >= 0.
  std::vector<std::int64_t> integers(std::int64_t lo, std::int64_t hi, long n = -1) const;

  /// Throws unless this object has "format" == `format` and "version" == `version`.
  void expect_format(const std::string& format, int version) const;

  /// Throws intent::Error for this field: "expected <expected>[, got <what is there>]".
  [[noreturn]] void fail(const std::string& expected) const;

  const nlohmann::json& json() const { return value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  const nlohmann::json& value_;
  std::string file_;
  std::string path_;
};

/// A new document: {"format": format, "version": version}, for writers to fill.
nlohmann::json new_document(const std::string& format, int version);

/// Reads and parses the JSON file at `path`. Throws intent::Error naming the file
/// when it cannot be read or is not valid JSON (with the parser's position).
nlohmann::json read_json_file(const std::string& path);
/// Parses `text`, the contents of `path`. Throws intent::Error naming `path`
/// when it is not valid JSON (with the parser's position).
nlohmann::json parse_json_text(const std::string& text, const std::string& path);

/// Writes `document` to `path` atomically (see write_file_atomic), pretty-printed.
void write_json_file(const std::string& path, const nlohmann::json& document);

}  // namespace intent
