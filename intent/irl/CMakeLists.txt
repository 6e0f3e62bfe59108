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
  laplace.cpp
  linear_map.cpp)
target_link_libraries(intent_irl PUBLIC intent_worlds PRIVATE OpenMP::OpenMP_CXX)
