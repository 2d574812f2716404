# One static library per module; sources are globbed so adding a file needs no CMake edit.
# The link lines encode the layer rules of DESIGN.md (a module sees only modules above it).
function(asvnav_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/asvnav/${name}/*.cpp)
  if(srcs)
    add_library(asvnav_${name} STATIC ${srcs})
    target_include_directories(asvnav_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(asvnav_${name} PRIVATE ${ASVNAV_WARNINGS})
    target_link_libraries(asvnav_${name} PUBLIC ${M_DEPS})
    # Eigen is parsed once per module, not once per file (CI build time).
    target_precompile_headers(asvnav_${name} PRIVATE <Eigen/Dense>)
  else()
    add_library(asvnav_${name} INTERFACE)
    target_include_directories(asvnav_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(asvnav_${name} INTERFACE ${M_DEPS})
  endif()
endfunction()

asvnav_module(core DEPS Eigen3::Eigen Boost::headers)
asvnav_module(geo DEPS asvnav_core ${GeographicLib_LIBRARIES})
asvnav_module(vessel DEPS asvnav_core)
asvnav_module(protocol DEPS asvnav_core)
asvnav_module(sensors DEPS asvnav_core asvnav_geo asvnav_protocol)
asvnav_module(filter DEPS asvnav_core asvnav_vessel)
asvnav_module(sim DEPS asvnav_core asvnav_vessel asvnav_sensors asvnav_protocol)
asvnav_module(eval DEPS asvnav_sim asvnav_filter Threads::Threads)
asvnav_module(analysis DEPS asvnav_core)
asvnav_module(io DEPS asvnav_eval asvnav_analysis yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)

target_precompile_headers(asvnav_io PRIVATE <nlohmann/json.hpp> <yaml-cpp/yaml.h>)

add_library(asvnav_all INTERFACE)
target_link_libraries(asvnav_all INTERFACE asvnav_io)
