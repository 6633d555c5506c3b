# apps: the octoclear command line; the only place that knows files, flags and exit codes.
# apps core (src/core/): the parts of the command line that are pure enough to unit-test on
# their own (the bench's bootstrap statistics, the --out directory); linked into the commands'
# module and by the apps unit tests, not installed.
file(GLOB APPS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(octoclear_apps_core STATIC ${APPS_CORE_SOURCES})
target_include_directories(octoclear_apps_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(octoclear_apps_core PUBLIC octoclear::world_model)
set_target_properties(octoclear_apps_core PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into a module

# Two parts, so that a process loads the heavy libraries (OMPL, FCL, OpenCV, PCL, ...) only when
# it runs a command: the executable `octoclear` (launcher/) answers `--version` itself and
# otherwise loads liboctoclear_cli.so, every command (src/), with dlopen and runs it.
file(GLOB_RECURSE APPS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER APPS_SOURCES EXCLUDE REGEX "/src/core/")
add_library(octoclear_cli MODULE ${APPS_SOURCES})
target_link_libraries(octoclear_cli PRIVATE octoclear_apps_core
  octoclear::world_model octoclear::perception octoclear::motion octoclear::pddl octoclear::tamp
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  opencv_core opencv_imgproc)
# The run report writes its JSON fields with the private JSON field helper (world_model/json_field/).
target_link_libraries(octoclear_cli PRIVATE $<BUILD_INTERFACE:octoclear_json_field>)
target_compile_definitions(octoclear_cli PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}"
  OCTOCLEAR_DATASETS_DIR="${OCTOCLEAR_DATASETS_DIR}")
# One exported symbol (octoclear_main): every other reference binds inside the module, as in an
# executable, so loading it costs no symbol lookups for octoclear's own code.
octoclear_link_loaded_module(octoclear_cli ${CMAKE_CURRENT_SOURCE_DIR}/launcher/cli_exports.map)
set_target_properties(octoclear_cli PROPERTIES OUTPUT_NAME octoclear_cli)
# An installed octoclear (bin/) finds its robots in ../share/octoclear (cmake/OctoclearInstall.cmake).
set_property(SOURCE src/motion_factory.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  OCTOCLEAR_INSTALLED_DATA_DIR_FROM_BIN="../${CMAKE_INSTALL_DATADIR}/octoclear")

add_executable(octoclear ${CMAKE_CURRENT_SOURCE_DIR}/launcher/octoclear_launcher.cpp)
target_link_libraries(octoclear PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(octoclear PRIVATE
  OCTOCLEAR_VERSION="${PROJECT_VERSION}"
  OCTOCLEAR_PLUGIN_RELATIVE_DIR="${OCTOCLEAR_PLUGIN_RELATIVE_DIR}")
# Building octoclear builds what it loads.
add_dependencies(octoclear octoclear_cli octoclear_bag_ros1)
