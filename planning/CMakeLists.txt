# Planners (DESIGN §7) arrive with their issue; grid policies already live in
# irl/hard_bellman.hpp. The target fixes the dependency direction now.
add_library(intent_planning INTERFACE)
target_link_libraries(intent_planning INTERFACE intent_irl intent_goals)
