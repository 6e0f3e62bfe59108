# Planning with an inferred objective (DESIGN §7). So far: the continuous cost
# field the planners minimise and FCL collision checking of nav2d worlds; the
# OMPL planners and Ipopt refinement arrive with their issue.
find_package(fcl REQUIRED)
add_library(intent_planning cost_field.cpp collision.cpp fine_grid.cpp)
target_link_libraries(intent_planning PUBLIC intent_irl intent_goals PRIVATE fcl)
