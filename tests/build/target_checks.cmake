# Included into the octoclear project by targets_alone.cmake (CMAKE_PROJECT_octoclear_INCLUDE)
# and run once every target exists (deferred to the end of the top-level CMakeLists.txt):
#  - checks that each library's project dependencies, followed transitively through the
#    libraries it links, are exactly the closure listed below, so a new edge (say tamp on
#    perception) fails until this layering is changed on purpose;
#  - adds one link check per library, link_check_<module>: an empty program that links the
#    whole archive of the library (every object file, not only those a program needs)
#    against the library's declared dependencies, so an undeclared one is an undefined
#    reference.
set(OCTOCLEAR_LIBRARIES world_model perception motion pddl tamp)
set(octoclear_closure_world_model "")
set(octoclear_closure_perception  world_model)
set(octoclear_closure_motion      world_model)
set(octoclear_closure_pddl        world_model)
set(octoclear_closure_tamp        motion pddl world_model)

# The project libraries `module` links, directly or through other project libraries, sorted.
function(octoclear_project_closure module out)
  set(seen)
  set(todo octoclear_${module})
  while(todo)
    list(POP_FRONT todo t)
    get_target_property(links ${t} LINK_LIBRARIES)
    foreach(l IN LISTS links)
      string(REGEX REPLACE "^octoclear(::|_)" "" name "${l}")
      if(name IN_LIST OCTOCLEAR_LIBRARIES AND NOT name IN_LIST seen)
        list(APPEND seen ${name})
        list(APPEND todo octoclear_${name})
      endif()
    endforeach()
  endwhile()
  list(SORT seen)
  set(${out} "${seen}" PARENT_SCOPE)
endfunction()

function(octoclear_target_checks)
  file(WRITE ${CMAKE_BINARY_DIR}/link_check_main.cpp "int main() { return 0; }\n")
  foreach(module ${OCTOCLEAR_LIBRARIES})
    octoclear_project_closure(${module} got)
    set(want "${octoclear_closure_${module}}")
    list(SORT want)
    if(NOT "${got}" STREQUAL "${want}")
      message(FATAL_ERROR "octoclear_${module} depends on the project libraries [${got}], "
                          "the layering says [${want}]")
    endif()
    add_executable(link_check_${module} ${CMAKE_BINARY_DIR}/link_check_main.cpp)
    target_link_libraries(link_check_${module} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,octoclear_${module}>")
  endforeach()
endfunction()

cmake_language(DEFER CALL octoclear_target_checks)
