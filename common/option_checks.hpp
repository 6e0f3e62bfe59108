#pragma once
// Range checks of configuration values, each throwing intent::Error whose field
// is `parameter`: the library's name for the value (a config field or an
// argument). The CLI shows it as its flag, Python as its keyword.

#include <string>

namespace intent {

/// Throws unless lo <= value <= hi.
void require_in_range(long long value, long long lo, long long hi, const std::string& parameter);
/// Throws unless value >= lo.
void require_at_least(long long value, long long lo, const std::string& parameter);
/// Throws unless value > 0 (NaN fails).
void require_positive(double value, const std::string& parameter);

}  // namespace intent
