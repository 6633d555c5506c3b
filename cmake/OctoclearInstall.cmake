# The installed package: `cmake --install build --prefix P` puts the five libraries, their
# public headers, the octoclear executable, the robots and the clearance domain under P, with
# P/lib/cmake/octoclear/octoclearConfig.cmake so that others can find_package(octoclear).
#   P/include/octoclear/<module>/   public headers
#   P/lib/liboctoclear_<module>.a   octoclear::<module>
#   P/bin/octoclear                 the command line (answers --version, loads the commands)
#   P/lib/octoclear/liboctoclear_cli.so       the commands (loaded by bin/octoclear)
#   P/lib/octoclear/liboctoclear_bag_ros1.so  the ROS 1 bag plugin (loaded on the first .bag)
#   P/share/octoclear/robots/       URDF + JSON robots (found by the installed executable)
#   P/share/octoclear/domains/      the clearance domain (PDDL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(OCTOCLEAR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/octoclear)
# Relative to the executable's folder: apps find the robots of an installed prefix this way.
set(OCTOCLEAR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/octoclear)

# module:folder of the module's sources (pddl lives inside tamp/).
foreach(entry world_model:world_model perception:perception motion:motion pddl:tamp/pddl tamp:tamp)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 module)
  list(GET entry 1 dir)
  set_target_properties(octoclear_${module} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(octoclear_${module} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/octoclear
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endforeach()
install(TARGETS octoclear_world_model octoclear_perception octoclear_motion octoclear_pddl octoclear_tamp
        EXPORT octoclearTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS octoclear RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The commands the executable loads and the ROS 1 bag plugin, found from bin/octoclear as
# ../lib/octoclear (OCTOCLEAR_PLUGIN_RELATIVE_DIR).
install(TARGETS octoclear_cli octoclear_bag_ros1 LIBRARY DESTINATION ${OCTOCLEAR_PLUGIN_INSTALL_SUBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/datasets/robots DESTINATION ${OCTOCLEAR_INSTALL_DATADIR})
install(FILES ${PROJECT_SOURCE_DIR}/tamp/domains/clearance.pddl DESTINATION ${OCTOCLEAR_INSTALL_DATADIR}/domains)

install(EXPORT octoclearTargets NAMESPACE octoclear:: DESTINATION ${OCTOCLEAR_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/octoclearConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/octoclearConfig.cmake
  INSTALL_DESTINATION ${OCTOCLEAR_INSTALL_CMAKEDIR}
  PATH_VARS OCTOCLEAR_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/octoclearConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/octoclearConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/octoclearConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/OctoclearImportedTargets.cmake
        DESTINATION ${OCTOCLEAR_INSTALL_CMAKEDIR})
