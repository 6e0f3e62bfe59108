#pragma once
// The instruction set the libraries were compiled for, as the compiler saw it (not the INTENT_MARCH flag's
// name: "native" on two machines can mean two instruction sets). Floating-point results depend on it to
// the last bits (vector width, fused multiply-adds), so tests that compare against numbers a build made
// read it to know whether to expect them to rounding.

#include <string>

namespace intent {

/// The vector extensions, FMA and the tuning target of this build, e.g. "avx512f avx2 fma tune=znver3"
/// or "sse4.2 tune=generic": the same string for builds that round alike.
std::string instruction_set();

}  // namespace intent
