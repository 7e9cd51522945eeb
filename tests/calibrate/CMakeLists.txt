rb_add_test(calibrate_tests
  SOURCES measurements_test.cpp replay_test.cpp shell_fem_test.cpp identifiability_test.cpp equilibria_test.cpp heldout_test.cpp
          options_test.cpp ceres_fit_test.cpp phantom_files_test.cpp
  LIBS rb_calibrate rb_test_expect)
# The GetFEM cross-check's 3D model (calibrate/reference/) against Euler-Bernoulli, ~2 s. Skipped
# (exit 77) where python3-getfem is not installed: it is not in ci/install-deps.sh.
add_test(NAME calibrate.getfem_cantilever
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/calibrate/reference/getfem_slab.py --cantilever
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(calibrate.getfem_cantilever PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
