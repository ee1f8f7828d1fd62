# The `bubbles` command. app_args_test: value parsers and progress formatting (no
# solver needed). app_cli_test: runs the built binary and checks exit codes and files.
bubbles_test(app_args_test LABELS unit SOURCES cli_args_test.cpp progress_test.cpp DEPS bubbles_cli_args)

bubbles_test(app_cli_test LABELS unit SOURCES cli_test.cpp DEPS bubbles_io bubbles_validation nlohmann_json::nlohmann_json)
target_compile_definitions(app_cli_test PRIVATE BUBBLES_EXE="$<TARGET_FILE:bubbles>"
                                                BUBBLES_VERSION="${PROJECT_VERSION}")
target_include_directories(app_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(app_cli_test bubbles)

# app_info_test: `bubbles info` on cache files the test writes, and `render DIR` of a
# cache with bubbles (runs the built binary, as app_cli_test does).
bubbles_test(app_info_test LABELS unit SOURCES info_test.cpp DEPS bubbles_io nlohmann_json::nlohmann_json)
target_compile_definitions(app_info_test PRIVATE BUBBLES_EXE="$<TARGET_FILE:bubbles>")
target_include_directories(app_info_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(app_info_test bubbles)

# Checkpoint and resume: kills a run with SIGKILL mid-frame and compares the resumed
# output with an uninterrupted run's.
bubbles_test(app_resume_test LABELS unit SOURCES resume_test.cpp DEPS bubbles_io nlohmann_json::nlohmann_json)
target_compile_definitions(app_resume_test PRIVATE BUBBLES_EXE="$<TARGET_FILE:bubbles>")
target_include_directories(app_resume_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(app_resume_test bubbles)

# `validate --all`: orders, markdown/gnuplot writers on fake results, the runner with a fake
# case runner, the plan against `validate --list`, flag errors (runs the binary; never the plan).
bubbles_test(app_validation_report_test LABELS unit SOURCES validation_report_test.cpp
             DEPS bubbles_validation_report nlohmann_json::nlohmann_json)
target_compile_definitions(app_validation_report_test PRIVATE BUBBLES_EXE="$<TARGET_FILE:bubbles>")
target_include_directories(app_validation_report_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
add_dependencies(app_validation_report_test bubbles)

# `bubbles info DIR`: the run summary from hand-written run.json and stats.jsonl records.
bubbles_test(app_run_summary_test LABELS unit SOURCES run_summary_test.cpp DEPS bubbles_cli)
