# One test executable per library; each folder's CMakeLists.txt adds its own with rb_add_test.
# Tests run from the source tree's root so they can read data/ by relative path.
# LABELS: ctest labels of every test of the executable. "sanitize" marks the executables the
# asan preset builds and runs (README's test command): the input readers and the mutation
# tests. The physics, rendering and training tests are left out there: under ASan they take
# several times their release time (minutes each) and read no untrusted input.
function(rb_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "RETRACTBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                                  LABELS "${T_LABELS}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)  # fixtures shared by the test executables
foreach(dir common backends render algorithms calibrate reports task suite demos runner python fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
