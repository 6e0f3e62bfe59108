add_executable(intent
  main.cpp
  task_input.cpp
  verb_world.cpp
  verb_demos.cpp
  verb_infer.cpp
  verb_score.cpp
  verb_sprites.cpp
  verb_tasks.cpp
  verb_scenes.cpp
  verb_meta_train.cpp
  verb_eval.cpp
  verb_goal.cpp
  verb_goal_eval.cpp
  verb_plan.cpp
  verb_bench.cpp
  bench_plan.cpp)
target_link_libraries(intent PRIVATE intent_planning intent_goals intent_mandril intent_irl intent_worlds CLI11::CLI11)
