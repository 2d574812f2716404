# libFuzzer targets: fuzz/*.cpp each define LLVMFuzzerTestOneInput. Needs clang.
# The libraries under test are instrumented too (coverage feedback and sanitizers inside the
# decoders, not only in the harness).
foreach(lib asvnav_core asvnav_protocol)
  get_target_property(type ${lib} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
endforeach()
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_custom_target(fuzz_all)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(fuzz_${name} ${src})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${name} PRIVATE asvnav_protocol)
  if(name STREQUAL "numeric_table")
    # The reader's two sources only, instrumented with the harness (the io library as a whole
    # would bring the filter, vessel and sensor libraries into the fuzz build).
    target_sources(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/asvnav/io/numeric_table.cpp
                                        ${PROJECT_SOURCE_DIR}/src/asvnav/io/output.cpp)
  endif()
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzz_all fuzz_${name})
endforeach()
