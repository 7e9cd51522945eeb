# The ML-Agents test files are encoded by libprotobuf from a .proto written from the documented
# schema: an encoder independent of rb_demos' own wire reader.
find_package(Protobuf REQUIRED)
protobuf_generate_cpp(RB_DEMOS_PROTO_SRCS RB_DEMOS_PROTO_HDRS mlagents_demo.proto)
set_source_files_properties(${RB_DEMOS_PROTO_SRCS} PROPERTIES COMPILE_OPTIONS "-w")  # generated

rb_add_test(demos_tests
  SOURCES demo_file_test.cpp expert_set_test.cpp psm_kinematics_test.cpp dvrk_import_test.cpp
          mlagents_import_test.cpp options_test.cpp grasped_starts_test.cpp ${RB_DEMOS_PROTO_SRCS}
  LIBS rb_demos protobuf::libprotobuf rb_test_expect)
target_include_directories(demos_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# The shipped set is what the documented command makes, byte for byte.
add_test(NAME demos_generate_reproduces_shipped_set
         COMMAND sh -c "\"$<TARGET_FILE:retractbench>\" demos generate --count 35 --seed 1 --backend xpbd --out \"${CMAKE_CURRENT_BINARY_DIR}/expert-35.csv\" && cmp \"${CMAKE_CURRENT_BINARY_DIR}/expert-35.csv\" data/demos/expert-35.csv"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
