// Which compiled variant of the sweep loops runs (sweep_loops.hpp). The variants
// are those intent/irl/CMakeLists.txt builds: INTENT_SWEEP_NATIVE (one, for the
// build machine) or the build's own -march plus the wider x86-64 levels it names.

#include <cstdlib>
#include <string>

#include "intent/common/error.hpp"
#include "intent/irl/sweep_loops.hpp"

namespace intent::irl::detail {

#ifdef INTENT_SWEEP_NATIVE
namespace native {
extern const SweepLoops kLoops;
}
#else
namespace baseline {
extern const SweepLoops kLoops;
}
#endif
#ifdef INTENT_SWEEP_X86_64_V3
namespace x86_64_v3 {
extern const SweepLoops kLoops;
}
#endif
#ifdef INTENT_SWEEP_X86_64_V4
namespace x86_64_v4 {
extern const SweepLoops kLoops;
}
#endif

namespace {

std::vector<const SweepLoops*> runnable() {
#ifdef INTENT_SWEEP_NATIVE
  std::vector<const SweepLoops*> out{&native::kLoops};
#else
  std::vector<const SweepLoops*> out{&baseline::kLoops};
#endif
#ifdef INTENT_SWEEP_X86_64_V3
  // The CPU's features and the OS's saving of the wide registers (libgcc checks both).
  if (__builtin_cpu_supports("x86-64-v3")) out.push_back(&x86_64_v3::kLoops);
#endif
#ifdef INTENT_SWEEP_X86_64_V4
  if (__builtin_cpu_supports("x86-64-v4")) out.push_back(&x86_64_v4::kLoops);
#endif
  return out;
}

const SweepLoops& choose() {
  const std::vector<const SweepLoops*>& variants = runnable_sweep_loops();
  const char* requested = std::getenv("INTENT_SWEEP_ISA");
  if (!requested || !*requested) return *variants.back();
  std::string names;
  for (const SweepLoops* v : variants) {
    if (v->name == std::string(requested)) return *v;
    names += (names.empty() ? "" : ", ") + std::string(v->name);
  }
  throw Error("", "INTENT_SWEEP_ISA",
              "'" + std::string(requested) +
                  "' is not a variant of the sweep loops that this build holds and this "
                  "CPU runs; expected one of: " +
                  names);
}

}  // namespace

const std::vector<const SweepLoops*>& runnable_sweep_loops() {
  static const std::vector<const SweepLoops*> variants = runnable();
  return variants;
}

const SweepLoops& sweep_loops() {
  static const SweepLoops& chosen = choose();
  return chosen;
}

}  // namespace intent::irl::detail
