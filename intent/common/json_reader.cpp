#include "intent/common/json_reader.hpp"

#include <cmath>
#include <sstream>

#include "intent/common/atomic_file.hpp"
#include "intent/common/error.hpp"

namespace intent {
namespace {

std::string describe(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "\"" + s + "\"";
  }
  if (v.is_number()) return v.dump();
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  return "an object";
}

std::string format_number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

JsonField::JsonField(const nlohmann::json& value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {}

void JsonField::fail(const std::string& expected) const {
  throw Error(file_, path_, "expected " + expected + ", got " + describe(value_));
}

JsonField JsonField::at(const std::string& key) const {
  if (!value_.is_object()) fail("an object");
  const std::string child = path_.empty() ? key : path_ + "." + key;
  auto it = value_.find(key);
  if (it == value_.end()) throw Error(file_, child, "missing");
  return JsonField(*it, file_, child);
}

JsonField JsonField::at(std::size_t i) const {
  if (!value_.is_array()) fail("an array");
  if (i >= value_.size()) throw Error(file_, path_, "index " + std::to_string(i) + " out of range");
  return JsonField(value_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

bool JsonField::has(const std::string& key) const {
  if (!value_.is_object()) return false;
  auto it = value_.find(key);
  return it != value_.end() && !it->is_null();
}

std::size_t JsonField::array_size() const {
  if (!value_.is_array()) fail("an array");
  return value_.size();
}

void JsonField::expect_array_size(std::size_t n) const {
  if (!value_.is_array() || value_.size() != n) fail("an array of " + std::to_string(n));
}

double JsonField::number() const {
  if (!value_.is_number()) fail("a number");
  const double x = value_.get<double>();
  if (!std::isfinite(x)) fail("a finite number");
  return x;
}

double JsonField::number_in(double lo, double hi, const std::string& what) const {
  const std::string expected =
      what.empty() ? "a number in [" + format_number(lo) + ", " + format_number(hi) + "]" : what;
  if (!value_.is_number()) fail(expected);
  const double x = value_.get<double>();
  if (!(x >= lo && x <= hi)) fail(expected);
  return x;
}

std::int64_t JsonField::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (value_.is_number_integer()) {
    const std::int64_t x = value_.get<std::int64_t>();
    if (value_.is_number_unsigned() && value_.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      fail(expected);
    if (x < lo || x > hi) fail(expected);
    return x;
  }
  if (value_.is_number_float()) {
    // Accept 3.0 for 3: hand-written files and other tools write integers so.
    const double x = value_.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && x >= static_cast<double>(lo) && x <= static_cast<double>(hi))
      return static_cast<std::int64_t>(x);
  }
  fail(expected);
}

std::string JsonField::string() const {
  if (!value_.is_string()) fail("a string");
  return value_.get<std::string>();
}

bool JsonField::boolean() const {
  if (!value_.is_boolean()) fail("true or false");
  return value_.get<bool>();
}

std::vector<double> JsonField::numbers(long n) const {
  if (!value_.is_array() || (n >= 0 && value_.size() != static_cast<std::size_t>(n)))
    fail(n >= 0 ? "an array of " + std::to_string(n) + " numbers" : "an array of numbers");
  std::vector<double> out(value_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i).number();
  return out;
}

std::uint64_t JsonField::unsigned_integer() const {
  if (value_.is_number_unsigned()) return value_.get<std::uint64_t>();
  if (value_.is_number_float()) return static_cast<std::uint64_t>(integer(0, INT64_MAX));  // 3.0 for 3, as integer()
  fail("an integer in [0, 18446744073709551615]");
}

std::vector<std::int64_t> JsonField::integers(std::int64_t lo, std::int64_t hi, long n) const {
  if (!value_.is_array() || (n >= 0 && value_.size() != static_cast<std::size_t>(n)))
    fail(n >= 0 ? "an array of " + std::to_string(n) + " integers" : "an array of integers");
  std::vector<std::int64_t> out(value_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i).integer(lo, hi);
  return out;
}

void JsonField::expect_format(const std::string& format, int version) const {
  if (!value_.is_object()) fail("a JSON object with \"format\": \"" + format + "\"");
  const std::string got = at("format").string();
  if (got != format) at("format").fail("\"" + format + "\"");
  const std::int64_t v = at("version").integer(0, INT32_MAX);
  if (v != version)
    throw Error(file_, path_.empty() ? "version" : path_ + ".version",
                "expected " + std::to_string(version) + " (the version this build reads), got " + std::to_string(v));
}

nlohmann::json new_document(const std::string& format, int version) {
  nlohmann::json j;
  j["format"] = format;
  j["version"] = version;
  return j;
}

nlohmann::json read_json_file(const std::string& path) { return parse_json_text(read_file(path), path); }

nlohmann::json parse_json_text(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."
    // or "[json.exception.out_of_range.406] number overflow parsing '1e999'".
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw Error(path, "", "malformed JSON (" + (pos == std::string::npos ? what : what.substr(pos + 2)) + ")");
  }
}

void write_json_file(const std::string& path, const nlohmann::json& document) {
  write_file_atomic(path, document.dump(1) + "\n");
}

}  // namespace intent
