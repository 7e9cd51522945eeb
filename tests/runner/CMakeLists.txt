rb_add_test(runner_tests SOURCES suite_config_test.cpp evaluation_seeds_test.cpp defaults_reproduce_test.cpp LIBS rb_runner)

# The Slurm executor on a real cluster (ci/slurm-up.sh starts one; .ci/run does): variants,
# cancelled and resubmitted, match the local executor.
add_test(NAME slurm_executor_matches_local
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_executor_test.sh $<TARGET_FILE:retractbench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_executor_matches_local PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# SIGKILL midway, rerun: the same files as an uninterrupted run; a finished suite is skipped.
add_test(NAME suite_killed_and_resumed_matches_uninterrupted
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh $<TARGET_FILE:retractbench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_killed_and_resumed_matches_uninterrupted PROPERTIES TIMEOUT 600)

# A suite with variants and validation: folders, manifests, the report's table, kill and resume.
add_test(NAME suite_variants_run_and_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/variants_resume_test.sh $<TARGET_FILE:retractbench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_variants_run_and_resume PROPERTIES TIMEOUT 600)

# Checkpoint selection on the validation starts: files, the choice, unchanged training, report.
add_test(NAME suite_select_checkpoint_on_validation
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/select_checkpoint_test.sh $<TARGET_FILE:retractbench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_select_checkpoint_on_validation PROPERTIES TIMEOUT 600)

# train resumed keeps its first start_time; eval refuses to replace the suite's evaluation.
add_test(NAME run_folder_train_resume_and_eval_overwrite
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_folder_cli_test.sh $<TARGET_FILE:retractbench>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(run_folder_train_resume_and_eval_overwrite PROPERTIES TIMEOUT 300)

# diagnose value-line / pulling on a tiny job: files, the report's figure, hostile inputs.
add_test(NAME diagnose_value_line_and_pulling
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/diagnose_cli_test.sh $<TARGET_FILE:retractbench>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(diagnose_value_line_and_pulling PROPERTIES TIMEOUT 300)
