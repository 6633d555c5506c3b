# tamp: the clearance domain, pose generation, Algorithm 1, baselines and the plan validator.
# The PDDL planner it calls is the library octoclear::pddl (tamp/pddl/), which tamp links
# privately: no public tamp header names a pddl type.
add_subdirectory(pddl)

file(GLOB_RECURSE TAMP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(octoclear_tamp ${TAMP_SOURCES})
add_library(octoclear::tamp ALIAS octoclear_tamp)
target_include_directories(octoclear_tamp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(octoclear_tamp
  PUBLIC octoclear::world_model octoclear::motion
  PRIVATE octoclear::pddl nlohmann_json::nlohmann_json opencv_core opencv_imgproc)
target_compile_definitions(octoclear_tamp PRIVATE
  OCTOCLEAR_TAMP_DOMAIN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/domains")

# The clearance domain is compiled in, so the binary needs no source tree at run time.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/domains/clearance.pddl OCTOCLEAR_CLEARANCE_DOMAIN_TEXT)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/clearance_domain_text.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/clearance_domain_text.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/domains/clearance.pddl)
target_sources(octoclear_tamp PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/clearance_domain_text.cpp)
target_link_libraries(octoclear_tamp PRIVATE $<BUILD_INTERFACE:octoclear_json_field>)
