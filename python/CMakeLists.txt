# The Python module `retractbench` (docs/python.md): a pybind11 extension `_core` over rb_task and rb_suite
# plus the pure-Python package beside it (spaces, the gymnasium-style Env, evaluate), assembled in
# ${CMAKE_CURRENT_BINARY_DIR} so `PYTHONPATH=build/python python3 -c "import retractbench"` works
# from the build tree without installation.

# Debian's interpreter is the one ci/install-deps.sh gives numpy, pytest and torch; prefer it over
# an interpreter earlier on PATH (pyenv, conda) unless the user names one with -DPython3_EXECUTABLE.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

# The extension is a shared object: the static libraries it links must be position independent.
set_property(TARGET rb_common rb_scene rb_backends rb_render rb_algorithms rb_task rb_suite
             PROPERTY POSITION_INDEPENDENT_CODE ON)

set(RB_PY_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/retractbench)
pybind11_add_module(rb_python_core MODULE NO_EXTRAS  # no LTO: a link of minutes on 2 cores
  src/module.cpp
  src/env_core.cpp
  src/vec_core.cpp
)
set_target_properties(rb_python_core PROPERTIES OUTPUT_NAME _core
                                                LIBRARY_OUTPUT_DIRECTORY ${RB_PY_PACKAGE})
target_link_libraries(rb_python_core PRIVATE rb_task rb_suite Threads::Threads)

# The package's Python files, copied beside the extension at every build.
file(GLOB RB_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/retractbench/*.py)
set(RB_PY_COPIES)
foreach(src ${RB_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${RB_PY_PACKAGE}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${RB_PY_PACKAGE}/${name}
                     DEPENDS ${src})
  list(APPEND RB_PY_COPIES ${RB_PY_PACKAGE}/${name})
endforeach()
add_custom_target(rb_python ALL DEPENDS ${RB_PY_COPIES} rb_python_core)

# Its pytest tests are registered by tests/python/CMakeLists.txt (CTest needs them after
# enable_testing()); they find the interpreter and the package through these.
set(RB_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "interpreter the module is built for")
set(RB_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the built module")
