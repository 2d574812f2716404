# The Python module `asvnav` (docs/library.md, "Python"): one translation unit linking the
# static module libraries (compiled as position-independent code when ASVNAV_BUILD_PYTHON is
# on, src/CMakeLists.txt). Debian's pybind11 and Python 3 headers; pybind11_add_module makes
# them SYSTEM includes, so -Werror applies to this file only.
# Debian's interpreter and headers (DESIGN.md: the python3 first on PATH may be another
# installation, without Debian's numpy), unless the cache names another.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
# NO_EXTRAS: no link-time optimisation of the module (its link would compile it again).
pybind11_add_module(asvnav_python MODULE NO_EXTRAS asvnav_py.cpp)
set_target_properties(asvnav_python PROPERTIES OUTPUT_NAME asvnav
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(asvnav_python PRIVATE ${ASVNAV_WARNINGS})
target_compile_definitions(asvnav_python PRIVATE ASVNAV_VERSION="${PROJECT_VERSION}")
target_link_libraries(asvnav_python PRIVATE asvnav_all)
# No precompiled header: for one translation unit it would not pay.
install(TARGETS asvnav_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
# The type stubs beside the module, in the build tree and installed (PEP 561's stub file).
configure_file(asvnav.pyi ${CMAKE_BINARY_DIR}/python/asvnav.pyi COPYONLY)
install(FILES asvnav.pyi DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
# The Debian package's dependency: the interpreter version the module is built for.
math(EXPR py_next "${Python3_VERSION_MINOR} + 1")
set(ASVNAV_PYTHON_DEPENDS
  "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${py_next})"
  PARENT_SCOPE)
