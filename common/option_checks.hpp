#pragma once
// Range checks of configuration values, each throwing intent::Error that
// names the command-line option (the message a user sees, exit 2).

#include <string>

namespace intent {

/// Throws unless lo <= value <= hi.
void require_in_range(long long value, long long lo, long long hi, const std::string& option);
/// Throws unless value >= lo.
void require_at_least(long long value, long long lo, const std::string& option);
/// Throws unless value > 0 (NaN fails).
void require_positive(double value, const std::string& option);

}  // namespace intent
