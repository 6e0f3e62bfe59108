# Planning with an inferred objective (DESIGN §7). So far: the continuous cost
# field the planners minimise; OMPL/FCL/Ipopt planners arrive with their issue.
add_library(intent_planning cost_field.cpp)
target_link_libraries(intent_planning PUBLIC intent_irl intent_goals)
