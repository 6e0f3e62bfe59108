add_library(intent_worlds
  mdp.cpp
  mdp_io.cpp
  grid_world.cpp
  world_io.cpp
  world_generation.cpp
  demonstrations.cpp
  reward_io.cpp
  reference_grid.cpp
  objectworld.cpp
  sprites.cpp
  meta_tasks.cpp
  task_set.cpp
  sprite_tasks.cpp
  grid_tasks.cpp
  tabletop.cpp
  tabletop_render.cpp
  tabletop_concepts.cpp
  tabletop_sampling.cpp
  tabletop_compound.cpp
  tabletop_io.cpp
  nav2d.cpp
  render_grid.cpp
  png.cpp
  plot.cpp)
target_link_libraries(intent_worlds PUBLIC intent_common Eigen3::Eigen opencv_core opencv_imgproc PRIVATE PNG::PNG)
target_include_directories(intent_worlds PUBLIC ${OpenCV_INCLUDE_DIRS})
