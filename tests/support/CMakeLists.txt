# rb_test_expect: ExpectError, the refusal check of the options and hostile-input tests.
add_library(rb_test_expect INTERFACE)
target_include_directories(rb_test_expect INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_test_expect INTERFACE rb_common GTest::gtest)

# rb_test_support: fixtures the tests share, kept out of the shipped libraries.
# fake_runs: a synthetic RUNS_DIR with the suite's layout (invented numbers) for the report tests.
add_library(rb_test_support fake_runs.cpp)
target_include_directories(rb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_test_support PUBLIC rb_reports PRIVATE nlohmann_json::nlohmann_json)

# The same RUNS_DIR as a command, for the Python tests and for looking at a report by hand. A
# test tool: built with the tests only, never installed.
add_executable(make_fake_runs make_fake_runs.cpp)
target_link_libraries(make_fake_runs PRIVATE rb_test_support)
