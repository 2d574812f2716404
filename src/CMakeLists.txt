# One static library per module; sources are globbed so adding a file needs no CMake edit.
# The link lines encode the layer rules of DESIGN.md (a module sees only modules above it).
function(asvnav_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/asvnav/${name}/*.cpp)
  if(srcs)
    add_library(asvnav_${name} STATIC ${srcs})
    target_include_directories(asvnav_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_compile_options(asvnav_${name} PRIVATE ${ASVNAV_WARNINGS})
    target_link_libraries(asvnav_${name} PUBLIC ${M_DEPS})
    if(ASVNAV_BUILD_PYTHON)
      # Linked into the Python extension, a shared object. No semantic interposition: the
      # library's functions inline and call each other as in the position-independent
      # executables the program and tests are anyway.
      set_target_properties(asvnav_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
      target_compile_options(asvnav_${name} PRIVATE -fno-semantic-interposition)
    endif()
    # A few unity files per module (CI build time). The release builds also parse Eigen once
    # per module, in a precompiled header; in the sanitizer build, with its few unity files,
    # that would cost more than it saves.
    set_target_properties(asvnav_${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    if(NOT ASVNAV_SANITIZER_SUITE)
      target_precompile_headers(asvnav_${name} PRIVATE <Eigen/Dense>)
    endif()
  else()
    add_library(asvnav_${name} INTERFACE)
    target_include_directories(asvnav_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(asvnav_${name} INTERFACE ${M_DEPS})
  endif()
  # Installed and exported as asvnav::<name> (cmake/packaging.cmake).
  set_target_properties(asvnav_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(asvnav::${name} ALIAS asvnav_${name})
  set_property(GLOBAL APPEND PROPERTY ASVNAV_MODULES asvnav_${name})
endfunction()

asvnav_module(core DEPS Eigen3::Eigen Boost::headers)
asvnav_module(geo DEPS asvnav_core ${GeographicLib_LIBRARIES})
asvnav_module(vessel DEPS asvnav_core)
asvnav_module(protocol DEPS asvnav_core)
asvnav_module(sensors DEPS asvnav_core asvnav_geo asvnav_protocol)
asvnav_module(filter DEPS asvnav_core asvnav_vessel)
asvnav_module(sim DEPS asvnav_core asvnav_vessel asvnav_sensors asvnav_protocol)
asvnav_module(nav DEPS asvnav_sensors asvnav_filter Threads::Threads)
asvnav_module(eval DEPS asvnav_nav asvnav_sim)
asvnav_module(analysis DEPS asvnav_core)
asvnav_module(io DEPS asvnav_eval asvnav_analysis yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
asvnav_module(device DEPS asvnav_io Threads::Threads)

if(NOT ASVNAV_SANITIZER_SUITE)
  target_precompile_headers(asvnav_io PRIVATE <nlohmann/json.hpp> <yaml-cpp/yaml.h>)
endif()

add_library(asvnav_all INTERFACE)
target_link_libraries(asvnav_all INTERFACE asvnav_device)
set_target_properties(asvnav_all PROPERTIES EXPORT_NAME asvnav)
add_library(asvnav::asvnav ALIAS asvnav_all)
