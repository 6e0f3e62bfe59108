#include "intent/common/instruction_set.hpp"

namespace intent {

std::string instruction_set() {
  std::string isa;
  const auto add = [&isa](const char* feature) { isa += (isa.empty() ? "" : " ") + std::string(feature); };
#if defined(__AVX512F__)
  add("avx512f");
#endif
#if defined(__AVX512VL__)
  add("avx512vl");
#endif
#if defined(__AVX2__)
  add("avx2");
#elif defined(__AVX__)
  add("avx");
#elif defined(__SSE4_2__)
  add("sse4.2");
#elif defined(__SSE2__)
  add("sse2");
#endif
#if defined(__FMA__)
  add("fma");
#endif
  // The tuning target decides the preferred vector width and so the order of vectorised reductions.
#if defined(__tune_znver4__)
  add("tune=znver4");
#elif defined(__tune_znver3__)
  add("tune=znver3");
#elif defined(__tune_znver2__)
  add("tune=znver2");
#elif defined(__tune_znver1__)
  add("tune=znver1");
#elif defined(__tune_skylake_avx512__)
  add("tune=skylake-avx512");
#elif defined(__tune_icelake_server__)
  add("tune=icelake-server");
#elif defined(__tune_sapphirerapids__)
  add("tune=sapphirerapids");
#elif defined(__tune_haswell__)
  add("tune=haswell");
#else
  add("tune=generic");
#endif
  return isa;
}

}  // namespace intent
