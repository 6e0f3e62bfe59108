# Planning with an inferred objective (DESIGN §7): the continuous cost field,
# FCL collision checking of nav2d worlds, the fine-grid reference, the OMPL
# planners and Ipopt refinement.
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)  # OMPL 1.5.2 has no imported target: OMPL_INCLUDE_DIRS / OMPL_LIBRARIES
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)  # Ipopt 3.11: headers under coin/
add_library(intent_planning cost_field.cpp collision.cpp fine_grid.cpp ompl_planner.cpp refine.cpp world_plan.cpp
  render_plan.cpp path_io.cpp goal_search.cpp)
target_include_directories(intent_planning PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(intent_planning PUBLIC intent_irl PRIVATE fcl ${OMPL_LIBRARIES} PkgConfig::IPOPT)
