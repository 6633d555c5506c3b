# pddl: octoclear's embedded PDDL planner (parser, writer, grounding, FF-style search, plan
# validator, external-planner adapter). It knows nothing of robots or scenes: its only
# project dependency is world_model, for octoclear::Error and atomic file writes.
file(GLOB PDDL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_pddl ${PDDL_SOURCES})
add_library(octoclear::pddl ALIAS octoclear_pddl)
target_include_directories(octoclear_pddl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Public: its functions throw octoclear::Error (world_model/error.h).
target_link_libraries(octoclear_pddl PUBLIC octoclear::world_model)
