file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/asvnav/*.cpp)
add_executable(asvnav ${app_srcs})
target_compile_options(asvnav PRIVATE ${ASVNAV_WARNINGS})
target_compile_definitions(asvnav PRIVATE ASVNAV_VERSION="${PROJECT_VERSION}"
  ASVNAV_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")
target_link_libraries(asvnav PRIVATE asvnav_all CLI11::CLI11)
# CLI11, nlohmann/json and Eigen are parsed once, not in each of the subcommand files.
target_precompile_headers(asvnav PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Dense>)
# Unity files of up to 8 sources (CI build time); each subcommand's code is in its own
# namespace, asvnav::app::<name>_command.
set_target_properties(asvnav PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_target_properties(asvnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(ASVNAV_SANITIZER_SUITE)
  set_target_properties(asvnav PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
