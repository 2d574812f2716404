# One GoogleTest executable per module folder (tests/<module>/*.cpp), globbed.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  get_filename_component(mod ${dir} NAME)
  if(ASVNAV_SANITIZER_SUITE AND mod STREQUAL "apps")
    continue() # the CLI tests run in the release suite only (CMakeLists.txt)
  endif()
  if(mod STREQUAL "ros" AND NOT ASVNAV_BUILD_ROS)
    continue() # the ROS node's tests, with the node (ros/CMakeLists.txt)
  endif()
  if(IS_DIRECTORY ${dir} AND NOT mod STREQUAL "data")
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(ASVNAV_SANITIZER_SUITE)
      # The files that hold only statistical Monte Carlo tests, which the sanitizer suite does
      # not run (Makefile, test-asan), are not compiled for it either.
      list(FILTER srcs EXCLUDE REGEX
        "/(consistency|ins_consistency|model_aiding|smoothed_estimator)_test\\.cpp$")
    endif()
    if(srcs)
      add_executable(test_${mod} ${srcs})
      target_compile_options(test_${mod} PRIVATE ${ASVNAV_WARNINGS})
      target_link_libraries(test_${mod} PRIVATE asvnav_all GTest::gtest GTest::gtest_main)
      if(mod STREQUAL "ros")
        target_link_libraries(test_${mod} PRIVATE asvnav_ros_frames)
      endif()
      target_precompile_headers(test_${mod} PRIVATE <gtest/gtest.h> <Eigen/Dense>)
      # Unity files of up to 8 tests (CI build time: about half the compile time of one file
      # each).
      set_target_properties(test_${mod} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
      target_compile_definitions(test_${mod} PRIVATE
        ASVNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
        ASVNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        ASVNAV_BIN="$<TARGET_FILE:asvnav>")
      if(mod STREQUAL "apps") # the CLI tests run the program
        add_dependencies(test_${mod} asvnav)
      endif()
      gtest_discover_tests(test_${mod} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
        DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

add_test(NAME layer_rules
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers ${PROJECT_SOURCE_DIR}/src/asvnav)

# The installed library, program and Debian package (scripts/test-package, docs/library.md).
if(NOT ASVNAV_SANITIZER_SUITE)
  add_test(NAME package_install
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-package ${CMAKE_BINARY_DIR})
  set_tests_properties(package_install PROPERTIES TIMEOUT 300)
endif()

# A sharded Monte Carlo study through scripts/slurm/montecarlo.sbatch on a single-node Slurm
# cluster on 127.0.0.1 that the script starts and stops (slurm-wlm and munge from
# scripts/install-deps; skipped without them or without root).
if(NOT ASVNAV_SANITIZER_SUITE)
  add_test(NAME slurm_montecarlo
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-slurm-montecarlo $<TARGET_FILE:asvnav>
      ${CMAKE_CURRENT_SOURCE_DIR}/data/montecarlo-30s.yaml)
  set_tests_properties(slurm_montecarlo PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 420)
endif()

# Short seeded libFuzzer run of fuzz/*.cpp (needs the fuzz preset build: `make build-fuzz`,
# which `make test` does first; skipped otherwise). Not repeated in the sanitizer suite: the
# fuzz build has ASan and UBSan already.
if(NOT ASVNAV_SANITIZE)
  add_test(NAME fuzz_short
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/run-fuzz-short ${PROJECT_SOURCE_DIR}/build/fuzz/fuzz 5)
  set_tests_properties(fuzz_short PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
endif()

# The Python module (bindings/, docs/library.md "Python"): pytest, one ctest per file of
# tests/python/ so that they run in parallel with the rest, with Debian's interpreter; the
# module from its build folder, the program for the comparisons.
if(ASVNAV_BUILD_PYTHON AND NOT ASVNAV_SANITIZER_SUITE)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python_${name} PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;ASVNAV_BIN=$<TARGET_FILE:asvnav>;ASVNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# The ROS node end to end (tests/ros/node_test.py: its own roscore on the loopback address, the
# node under roslaunch on a simulated recording through file: devices, a rospy subscriber). Its
# processes are ended by the script, which gives up after 100 s, inside this timeout. Run alone:
# its subscriber's load (some 1000 messages a second into rospy) delays the real-time CLI tests
# run beside it (it made LiveCli.UnpluggedDevicesAreReopenedAndTheFilterCarriesOn miss its
# reacquisition time).
if(ASVNAV_BUILD_ROS AND NOT ASVNAV_SANITIZER_SUITE)
  add_test(NAME ros_node
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros/node_test.py
      $<TARGET_FILE:asvnav> $<TARGET_FILE:asvnav_ros> ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/ros)
  set_tests_properties(ros_node PROPERTIES TIMEOUT 120 RUN_SERIAL ON)
  # The bags without a master (tests/ros/bag_test.py): export-bag read with rosbag, import-bag
  # and filter --bag against filter on the recording, the importer's errors.
  add_test(NAME ros_bag
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros/bag_test.py $<TARGET_FILE:asvnav>
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(ros_bag PROPERTIES TIMEOUT 120)
endif()
