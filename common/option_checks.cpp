#include "common/option_checks.hpp"

#include "common/error.hpp"

namespace intent {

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
  if (!(value > 0)) throw Error("", parameter, "expected a positive number, got " + std::to_string(value));
}

}  // namespace intent
