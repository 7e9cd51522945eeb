# Mutation tests of every input reader (docs/formats.md); run in both CI passes.
rb_add_test(fuzz_tests SOURCES mutation_test.cpp LIBS rb_reports rb_test_support rb_calibrate rb_demos rb_suite rb_algorithms
            LABELS sanitize)
