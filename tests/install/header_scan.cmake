# Fails when a public header exposes PCL, FCL, OMPL or KDL (their includes or their types):
# those stay private to the module that uses them.
#   cmake -DSOURCE_DIR=... -P header_scan.cmake
# <module>/include/ and, for a library inside another module's folder (tamp/pddl), <module>/<lib>/include/.
file(GLOB_RECURSE headers "${SOURCE_DIR}/*/include/octoclear/*.h" "${SOURCE_DIR}/*/*/include/octoclear/*.h")
if(NOT headers)
  message(FATAL_ERROR "no public headers under ${SOURCE_DIR}/*/include or ${SOURCE_DIR}/*/*/include")
endif()
set(bad)
foreach(h ${headers})
  file(STRINGS "${h}" hits REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](pcl|fcl|ompl|kdl|flann)/|(^|[^A-Za-z0-9_])(pcl|fcl|ompl|KDL|flann)::")
  foreach(line IN LISTS hits)
    string(REGEX REPLACE "//.*$" "" code "${line}")  # comments may name them
    if(code MATCHES "#[ \t]*include|(pcl|fcl|ompl|KDL|flann)::")
      list(APPEND bad "${h}: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH headers count)
if(bad)
  string(REPLACE ";" "\n" bad "${bad}")
  message(FATAL_ERROR "public headers expose private dependencies:\n${bad}")
endif()
message("${count} public headers, none exposes PCL, FCL, OMPL or KDL")
