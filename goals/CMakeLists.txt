# FLO goal classifiers (DESIGN §5) arrive with their issue; the target exists now
# so that the dependency graph worlds <- goals <- planning is fixed from the start.
add_library(intent_goals INTERFACE)
target_link_libraries(intent_goals INTERFACE intent_worlds)
