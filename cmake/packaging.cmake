# Installation (docs/library.md): the module libraries with their headers, the asvnav program,
# the configuration files and figure scripts under share/asvnav/, the Python module under
# lib/python3/dist-packages/ (bindings/CMakeLists.txt; /usr/lib/python3/dist-packages in the
# Debian package, on Debian's python3 path), an exported CMake package
# (asvnav::<module> and asvnav::asvnav, with a version file), a pkg-config file and a man page
# generated from the command-line help. `make deb` packs the same with CPack into a Debian
# package.
include(CMakePackageConfigHelpers)
get_property(asvnav_modules GLOBAL PROPERTY ASVNAV_MODULES)
install(TARGETS ${asvnav_modules} asvnav_all EXPORT asvnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The API (docs/library.md, "Headers"): what a user of the library includes. Installed are these
# and the asvnav headers they include, transitively; the others stay private to the build.
set(ASVNAV_API_HEADERS
  core/error.h core/types.h core/time.h core/units.h core/rotation.h core/random.h
  core/fix_quality.h
  geo/local_ned.h geo/normal_gravity.h
  vessel/params.h vessel/dynamics.h vessel/actuation.h vessel/waves.h vessel/discrete_model.h
  protocol/stim300.h protocol/stim300_framer.h protocol/stim300_service.h protocol/nmea.h
  protocol/tss1.h protocol/em3000.h protocol/crc32.h
  sensors/stim300_driver.h sensors/gnss_driver.h sensors/imu_model.h sensors/gnss_model.h
  sensors/samples.h
  filter/options.h filter/estimator.h filter/ekf.h filter/ins.h filter/ins_models.h
  filter/smoother.h filter/complementary.h filter/measurement_models.h filter/process_model.h
  sim/scenario.h sim/truth.h sim/sensor_emulator.h sim/perturbation.h
  nav/pipeline.h nav/heave.h nav/solution.h nav/output_formats.h
  eval/montecarlo.h eval/study.h eval/requirements.h eval/thu.h eval/statistics.h
  analysis/allan.h analysis/whiteness.h analysis/static_noise.h analysis/sysid.h
  analysis/thrust_table.h
  io/filter_config.h io/scenario_config.h io/sensor_config.h io/vessel_config.h io/recording.h
  io/montecarlo_config.h io/pipeline_config.h io/simulation_recording.h
  device/live_system.h device/live_config.h)
set(asvnav_todo ${ASVNAV_API_HEADERS})
set(asvnav_headers "")
while(asvnav_todo)
  list(POP_FRONT asvnav_todo h)
  if(h IN_LIST asvnav_headers)
    continue()
  endif()
  list(APPEND asvnav_headers ${h})
  set(f ${PROJECT_SOURCE_DIR}/src/asvnav/${h})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${f}) # an include changes the set
  file(STRINGS ${f} incs REGEX "^#include \"asvnav/")
  foreach(l ${incs})
    string(REGEX REPLACE "^#include \"asvnav/([^\"]+)\".*" "\\1" inc "${l}")
    list(APPEND asvnav_todo ${inc})
  endforeach()
endwhile()
foreach(h ${asvnav_headers})
  get_filename_component(d ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/src/asvnav/${h}
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/asvnav/${d})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/asvnav/config)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/asvnav/python
  FILES_MATCHING PATTERN "*.py")
install(EXPORT asvnavTargets NAMESPACE asvnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asvnav)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/asvnavConfig.cmake.in
  ${CMAKE_BINARY_DIR}/asvnavConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asvnav)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/asvnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/asvnavConfig.cmake ${CMAKE_BINARY_DIR}/asvnavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asvnav)
configure_file(${PROJECT_SOURCE_DIR}/cmake/asvnav.pc.in ${CMAKE_BINARY_DIR}/asvnav.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/asvnav.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(NOT ASVNAV_SANITIZER_SUITE) # the program is built in the release configuration only
  install(TARGETS asvnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  find_program(HELP2MAN help2man REQUIRED)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/asvnav.1
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/make-man $<TARGET_FILE:asvnav> ${CMAKE_BINARY_DIR}/asvnav.1
    DEPENDS asvnav ${PROJECT_SOURCE_DIR}/scripts/make-man VERBATIM)
  add_custom_target(man ALL DEPENDS ${CMAKE_BINARY_DIR}/asvnav.1)
  install(FILES ${CMAKE_BINARY_DIR}/asvnav.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Debian package: everything above in one package. Its shared-library dependencies come
# from dpkg-shlibdeps; python3 with matplotlib draws the figures; the -dev packages of the
# headers' dependencies are suggested for building against the library.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME asvnav)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "State estimation for an autonomous survey vessel (STIM300 IMU, RTK GNSS, vessel model)")
set(CPACK_PACKAGE_CONTACT "asvnav developers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy")
if(ASVNAV_BUILD_PYTHON) # the module is built for one interpreter version's ABI
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${CPACK_DEBIAN_PACKAGE_DEPENDS}, ${ASVNAV_PYTHON_DEPENDS}")
endif()
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
  "libeigen3-dev, libgeographiclib-dev, libyaml-cpp-dev, libfmt-dev, nlohmann-json3-dev, libboost-dev")
if(ASVNAV_BUILD_ROS) # roslaunch and roscore for the node's launch files (docs/ros.md, "Install")
  string(APPEND CPACK_DEBIAN_PACKAGE_SUGGESTS ", ros-core")
endif()
include(CPack)
