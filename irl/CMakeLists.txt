add_library(intent_irl
  sweep_kernels.cpp
  deterministic_sweeps.cpp
  soft_bellman.cpp
  maxent.cpp
  hard_bellman.cpp
  metrics.cpp
  experts.cpp
  lbfgs.cpp
  maxent_irl.cpp
  mlp_reward.cpp
  feature_reward.cpp
  nonlinear_benchmark.cpp
  laplace.cpp
  mandril/model_spec.cpp)
target_link_libraries(intent_irl PUBLIC intent_worlds PRIVATE OpenMP::OpenMP_CXX)

# MandRIL: the LibTorch part of irl/, in its own target so that only what needs
# torch compiles against it (each torch TU costs ~25 s; the PCH pays that once).

add_library(intent_mandril
  mandril/reward_model.cpp
  mandril/maxent_bridge.cpp
  mandril/mandril.cpp
  mandril/evaluate.cpp
  mandril/eval_summary.cpp
  mandril/plan_eval.cpp)
target_link_libraries(intent_mandril PUBLIC intent_irl intent_planning intent_torch_common)
target_precompile_headers(intent_mandril PRIVATE <torch/torch.h>)
