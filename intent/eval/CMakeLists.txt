# The evaluation protocols (DESIGN §9): the tables of `intent eval` and Python's intent.eval_*, above
# the learners and the planners they measure. None of these sources includes LibTorch.
add_library(intent_eval
  irl_eval.cpp
  irl_eval_tasks.cpp
  irl_eval_summary.cpp
  deep_irl_eval.cpp
  plan_episodes.cpp
  plan_eval.cpp
  goal_eval.cpp
  goal_families.cpp
  goal_eval_summary.cpp
  goal_calibration.cpp
  detection_eval.cpp
  goal_plan_eval.cpp)
target_link_libraries(intent_eval PUBLIC intent_mandril intent_goals intent_planning)
