# The Python module's pytest files (python/tests/) under CTest.
# pytest under CTest, one test per file so ctest -j runs them side by side. A file that
# collects no test makes pytest exit 5, which fails like any other non-zero status.
set(RB_PY_TEST_ENV
    "PYTHONPATH=${RB_PYTHON_PACKAGE_DIR}"
    "RETRACTBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "RETRACTBENCH_EXE=$<TARGET_FILE:retractbench>"
    "RETRACTBENCH_MAKE_FAKE_RUNS=$<TARGET_FILE:make_fake_runs>"
    "PYTHONDONTWRITEBYTECODE=1")
file(GLOB RB_PY_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
foreach(test ${RB_PY_TESTS})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${RB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${RB_PY_TEST_ENV}" TIMEOUT 600)
endforeach()
# The example end to end at small scale: DAgger with torch, evaluate(), a report beside
# synthetic PPO and GAIL runs (python/tests/run_example.sh).
add_test(NAME python.example_bc_agent
         COMMAND bash ${PROJECT_SOURCE_DIR}/python/tests/run_example.sh ${RB_PYTHON_EXECUTABLE}
                 $<TARGET_FILE:retractbench> $<TARGET_FILE:make_fake_runs>
                 ${RB_PYTHON_PACKAGE_DIR}/example-test
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.example_bc_agent PROPERTIES ENVIRONMENT "${RB_PY_TEST_ENV}" TIMEOUT 600)
