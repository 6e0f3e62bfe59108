#include "intent/common/option_checks.hpp"

#include <cmath>
#include <cstdio>

#include "intent/common/error.hpp"

namespace intent {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

void require_in_range(long long value, long long lo, long long hi, const std::string& parameter) {
  if (value < lo || value > hi)
    throw Error("", parameter,
                "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    std::to_string(value));
}

void require_at_least(long long value, long long lo, const std::string& parameter) {
  if (value < lo)
    throw Error("", parameter, "expected an integer >= " + std::to_string(lo) + ", got " + std::to_string(value));
}

void require_positive(double value, const std::string& parameter) {
  if (!(value > 0)) throw Error("", parameter, "expected a positive number, got " + number(value));
}

void require_finite_at_least(double value, double lo, const std::string& parameter) {
  if (!(value >= lo && std::isfinite(value)))
    throw Error("", parameter, "expected a finite number >= " + number(lo) + ", got " + number(value));
}

void require_number_in_range(double value, double lo, double hi, const std::string& parameter) {
  if (!(value >= lo && value <= hi))
    throw Error("", parameter, "expected a number in [" + number(lo) + ", " + number(hi) + "], got " + number(value));
}

void require_finite(double value, const std::string& parameter) {
  if (!std::isfinite(value)) throw Error("", parameter, "expected a finite number, got " + number(value));
}

void require_known(const std::string& name, const std::string& parameter) {
  if (name.empty()) throw Error("", parameter, "expected one of the option's named values, got an unnamed one");
}

}  // namespace intent
