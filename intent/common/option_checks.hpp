#pragma once
// Range checks of configuration values, each throwing intent::Error whose field
// is `parameter`: the library's name for the value (a config field or an
// argument). The CLI shows it as its flag, Python as its keyword. The options
// structs' validate() are made of these (Ceres' Options::IsValid): each throws
// for the first field out of range, and the library calls it at its entry.

#include <string>

namespace intent {

/// Throws unless lo <= value <= hi.
void require_in_range(long long value, long long lo, long long hi, const std::string& parameter);
/// Throws unless value >= lo.
void require_at_least(long long value, long long lo, const std::string& parameter);
/// Throws unless value > 0 (NaN fails).
void require_positive(double value, const std::string& parameter);
/// Throws unless value >= lo and finite (NaN and infinities fail).
void require_finite_at_least(double value, double lo, const std::string& parameter);
/// Throws unless lo <= value <= hi (NaN fails).
void require_number_in_range(double value, double lo, double hi, const std::string& parameter);
/// Throws unless value is finite.
void require_finite(double value, const std::string& parameter);
/// Throws unless `name`, the enum's to_string() of a value, is not empty: a value cast from an integer
/// that names none of the enum's values has no name.
void require_known(const std::string& name, const std::string& parameter);

}  // namespace intent
