# Two builds of one CLI. intent-torch has every verb. intent has those that
# need no LibTorch (world, demos, infer, score, plan, sprites, scenes) and
# hands every other call to intent-torch (cli/torch_forwarding.cpp): loading
# LibTorch's libraries costs ~1 s per process, which `intent --version`,
# `intent infer --model linear` and the planner calls should not pay.
add_library(intent_cli_common OBJECT
  error_flags.cpp
  planner_options.cpp
  task_input.cpp
  verb_world.cpp
  verb_demos.cpp
  verb_infer.cpp
  verb_score.cpp
  verb_sprites.cpp
  verb_scenes.cpp
  verb_plan.cpp)
target_link_libraries(intent_cli_common PUBLIC intent_planning intent_irl intent_worlds CLI11::CLI11)

add_executable(intent main.cpp torch_forwarding.cpp)
target_compile_definitions(intent PRIVATE INTENT_WITH_TORCH=0)
target_link_libraries(intent PRIVATE intent_cli_common)

add_executable(intent-torch
  main.cpp
  meta_options.cpp
  infer_learned.cpp
  goal_scorer.cpp
  verb_tasks.cpp
  verb_meta_train.cpp
  verb_eval.cpp
  verb_goal.cpp
  verb_goal_eval.cpp
  verb_goal_detect_eval.cpp
  verb_goal_calibrate.cpp
  verb_eval_plan.cpp
  verb_eval_deep_irl.cpp
  verb_model.cpp
  verb_bench.cpp
  bench_plan.cpp)
target_compile_definitions(intent-torch PRIVATE INTENT_WITH_TORCH=1)
target_link_libraries(intent-torch PRIVATE intent_cli_common intent_limit_kernel intent_eval)
# intent runs intent-torch from its own directory: building one builds both.
add_dependencies(intent intent-torch)
