# The tools: the synil_* programs (option parsing over the libraries), their CLI tests and the
# tiny test policy and reward model the later tests use.

add_executable(synil_score src/tools/synil_score.cpp)
target_link_libraries(synil_score synil_cli synil_data)

add_executable(synil_bench_synergy src/tools/synil_bench_synergy.cpp)
target_link_libraries(synil_bench_synergy synil_cli synil_core)

foreach(tool synil_train_reward synil_bench_iql synil_bench_sac)
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} synil_cli synil_data synil_learning)
endforeach()
add_executable(synil_train_policy src/tools/synil_train_policy.cpp)
target_link_libraries(synil_train_policy synil_cli synil_data synil_rollout)

add_executable(synil_evaluate src/tools/synil_evaluate.cpp)
target_link_libraries(synil_evaluate synil_cli synil_rollout)

add_executable(synil_report src/tools/synil_report.cpp)
target_link_libraries(synil_report synil_cli synil_data synil_reward_report)

add_executable(synil_dataset_stats src/tools/synil_dataset_stats.cpp)
target_link_libraries(synil_dataset_stats synil_cli synil_data synil_eval)

add_executable(synil_convert src/tools/synil_convert.cpp)
target_link_libraries(synil_convert synil_cli synil_data)

add_executable(synil_collect src/tools/synil_collect.cpp)
target_link_libraries(synil_collect synil_cli synil_sim synil_data)

add_executable(synil_pipeline src/tools/synil_pipeline.cpp)
target_link_libraries(synil_pipeline synil_cli synil_results synil_pipeline_core)

add_executable(synil_bench_sim src/tools/synil_bench_sim.cpp)
target_link_libraries(synil_bench_sim synil_cli synil_sim)
add_executable(synil_doctor src/tools/synil_doctor.cpp)
target_link_libraries(synil_doctor synil_cli synil_doctor_input synil_doctor_lib yaml-cpp)
# synil_convert --trim-idle / --drop / --keep-top act on a doctor report.
target_link_libraries(synil_convert synil_doctor_input)
add_executable(synil_tune src/tools/synil_tune.cpp)
target_link_libraries(synil_tune synil_cli synil_tuning synil_tuned_params synil_sim synil_data)
# synil_score --params and synil_train_reward --params (synil_tune's tuned.yaml).
target_link_libraries(synil_score synil_tuned_params)
target_link_libraries(synil_train_reward synil_tuned_params)
# synil_score --shard / --merge.
target_sources(synil_score PRIVATE src/tools/score_shards.cpp)
target_link_libraries(synil_score yaml-cpp)
# The machine's own floor for `make bench`: Debian's OpenBLAS (libopenblas0-pthread ships the
# library without a development link; the netlib cblas.h of libblas-dev declares the same ABI).
find_library(SYNIL_OPENBLAS NAMES openblas libopenblas.so.0
  PATHS /usr/lib/x86_64-linux-gnu/openblas-pthread /usr/lib/aarch64-linux-gnu/openblas-pthread)
if(SYNIL_OPENBLAS)
  add_executable(synil_bench_blas_floor src/tools/synil_bench_blas_floor.cpp)
  target_link_libraries(synil_bench_blas_floor synil_cli ${SYNIL_OPENBLAS})
  install(TARGETS synil_bench_blas_floor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(WARNING "OpenBLAS not found: make bench prints no DGEMM/SGEMM floor")
endif()

# The reward service's benchmark client (annotate_transitions vs annotate_transitions_batch).
add_executable(synil_bench_reward_service src/tools/synil_bench_reward_service.cpp)
target_link_libraries(synil_bench_reward_service synil_learning ${catkin_LIBRARIES})
add_dependencies(synil_bench_reward_service ${PROJECT_NAME}_generate_messages_cpp)

# r(s, a) of every transition by a reward model (was synil_score --reward-model): the only
# torch user among the scoring tools, so synil_score links no LibTorch.
add_executable(synil_reward_annotate src/tools/synil_reward_annotate.cpp)
target_link_libraries(synil_reward_annotate synil_cli synil_data synil_learning)
add_executable(synil_make_d4rl src/tools/synil_make_d4rl.cpp)
target_link_libraries(synil_make_d4rl synil_cli synil_d4rl_sac synil_d4rl_datasets synil_io)
# The D4RL correlation table: SSRR reward vs a dataset's own rewards per window.
add_executable(synil_reward_correlation src/tools/synil_reward_correlation.cpp)
target_link_libraries(synil_reward_correlation synil_cli synil_data synil_learning)
# The IQL benchmark times torch's SGEMM itself (the floor of the step).
target_include_directories(synil_bench_iql SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(synil_bench_iql ${TORCH_LIBRARIES})
target_include_directories(synil_bench_sac SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(synil_bench_sac ${TORCH_LIBRARIES})
add_executable(synil_pusht_reward src/tools/synil_pusht_reward.cpp)
target_link_libraries(synil_pusht_reward synil_cli synil_data synil_pusht)
# synil_pusht_reward --successor-rewards replays each demo's last action on PushTTask.
target_sources(synil_pusht_reward PRIVATE src/tools/pusht_replay.cpp)
target_include_directories(synil_pusht_reward PRIVATE src/tools)
target_link_libraries(synil_pusht_reward synil_pusht_sim)
add_executable(synil_validate src/tools/synil_validate.cpp)
target_link_libraries(synil_validate synil_cli synil_validation synil_doctor_input synil_doctor_lib
  synil_tuned_params synil_learning synil_io synil_deminf yaml-cpp)
# synil_reward_correlation's windows come from the same code as synil_validate's window level.
target_link_libraries(synil_reward_correlation synil_validation)
# synil_curate: keep the best-ranked episodes, in the input's own form (docs/curation.md).
add_executable(synil_curate src/tools/synil_curate.cpp)
target_link_libraries(synil_curate synil_cli synil_validation synil_doctor_input synil_doctor_lib
  synil_tuned_params synil_learning synil_io synil_deminf yaml-cpp)
add_executable(synil_pusht_fidelity src/tools/synil_pusht_fidelity.cpp src/tools/pusht_replay.cpp)
target_link_libraries(synil_pusht_fidelity synil_cli synil_io synil_pusht_sim synil_pusht)
add_executable(synil_peer_scores src/tools/synil_peer_scores.cpp)
target_link_libraries(synil_peer_scores synil_cli synil_peer_scorers synil_deminf synil_data)
# make bench: DemInf's scorer phase by phase, beside PyTorch (scripts/bench_deminf.py).
add_executable(synil_bench_deminf src/tools/synil_bench_deminf.cpp)
target_link_libraries(synil_bench_deminf synil_cli synil_deminf synil_data)
list(APPEND SYNIL_INSTALL_TARGETS synil_pipeline synil_score synil_convert synil_collect synil_train_reward synil_train_policy synil_evaluate synil_report synil_dataset_stats synil_bench_iql synil_bench_sac synil_bench_synergy synil_bench_sim synil_doctor synil_tune synil_bench_reward_service synil_reward_annotate synil_make_d4rl synil_reward_correlation synil_pusht_reward synil_validate synil_curate synil_pusht_fidelity synil_peer_scores synil_bench_deminf)
if(CATKIN_ENABLE_TESTING)
  synil_add_unit_test(test_synil_score_cli synil_data)
  add_dependencies(test_synil_score_cli synil_score)
  synil_add_unit_test(test_synil_convert_cli synil_data)
  add_dependencies(test_synil_convert_cli synil_convert)
  # A pipeline run end to end: a gtest of the full tier only (`make test`), outside
  # run_tests_synil_gtest, the fast tier of `make test-unit`. It runs synil_pipeline, so every
  # tool the plan starts (TOOLS) must be built before it runs.
  function(synil_add_end_to_end_test name)
    cmake_parse_arguments(E2E "" "" "TOOLS" ${ARGN})
    catkin_add_executable_with_gtest(${name} test/unit/${name}.cpp EXCLUDE_FROM_ALL)
    add_dependencies(tests ${name})
    target_link_libraries(${name} synil_data synil_learning gtest_main)
    target_compile_definitions(${name} PRIVATE ${SYNIL_TEST_DEFINITIONS}
      SYNIL_PIPELINE_BIN="$<TARGET_FILE:synil_pipeline>")
    catkin_run_tests_target(end_to_end ${name} gtest-${name}.xml
      COMMAND "$<TARGET_FILE:${name}> --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/gtest-${name}.xml"
      DEPENDENCIES ${name})
    add_dependencies(${name} synil_pipeline ${E2E_TOOLS})
  endfunction()
  set(SYNIL_PIPELINE_TOOLS synil_collect synil_score synil_train_reward synil_train_policy
    synil_evaluate synil_report synil_dataset_stats)
  # The pipeline end to end (minutes).
  synil_add_end_to_end_test(test_synil_pipeline TOOLS ${SYNIL_PIPELINE_TOOLS})
  # The curation rows end to end on a tiny arm profile (about a minute).
  synil_add_end_to_end_test(test_curation_pipeline
    TOOLS ${SYNIL_PIPELINE_TOOLS} synil_curate synil_validate synil_peer_scores)
  # A tiny BC policy made at build time for the policy-node rostest (determinism, not quality).
  set(SYNIL_TEST_POLICY ${CMAKE_CURRENT_BINARY_DIR}/test_policy.pt)
  add_custom_command(OUTPUT ${SYNIL_TEST_POLICY}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos
    COMMAND $<TARGET_FILE:synil_collect> --output ${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos
            --operators better_operator_1 --episodes 2 > /dev/null 2>&1
    COMMAND $<TARGET_FILE:synil_train_policy> --input ${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos
            --algo bc --config ${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_learning.yaml --seed 0
            --out ${SYNIL_TEST_POLICY} --quiet
    DEPENDS synil_collect synil_train_policy ${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_learning.yaml
    COMMENT "synil: a tiny test policy")
  add_custom_target(synil_test_policy ALL DEPENDS ${SYNIL_TEST_POLICY})
  # synil_evaluate's JSON output, on the tiny test policy.
  catkin_add_gtest(test_synil_evaluate_cli test/unit/test_synil_evaluate_cli.cpp)
  target_link_libraries(test_synil_evaluate_cli gtest_main)
  target_compile_definitions(test_synil_evaluate_cli PRIVATE
    SYNIL_EVALUATE_BIN="$<TARGET_FILE:synil_evaluate>" SYNIL_TEST_POLICY="${SYNIL_TEST_POLICY}")
  add_dependencies(test_synil_evaluate_cli synil_evaluate synil_test_policy)
  set(SYNIL_TEST_REWARD ${CMAKE_CURRENT_BINARY_DIR}/test_reward.pt)
  add_custom_command(OUTPUT ${SYNIL_TEST_REWARD}
    COMMAND $<TARGET_FILE:synil_train_reward> --input ${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos
            --config ${CMAKE_CURRENT_SOURCE_DIR}/test/data/tiny_learning.yaml --seed 0
            --out ${SYNIL_TEST_REWARD} > /dev/null 2>&1
    DEPENDS ${SYNIL_TEST_POLICY} synil_train_reward
    COMMENT "synil: a tiny test reward model")
  add_custom_target(synil_test_reward ALL DEPENDS ${SYNIL_TEST_REWARD})
  # Both targets see test_policy.pt's rule; without this order a parallel build runs it twice
  # at once, and each run deletes the other's demos.
  add_dependencies(synil_test_reward synil_test_policy)
  synil_add_unit_test(test_score_shards synil_io)
  add_dependencies(test_score_shards synil_score)
  # On the tiny test reward model and its demonstrations (made at build time).
  synil_add_unit_test(test_synil_reward_annotate_cli synil_data synil_learning)
  target_compile_definitions(test_synil_reward_annotate_cli PRIVATE
    SYNIL_REWARD_ANNOTATE_BIN="$<TARGET_FILE:synil_reward_annotate>"
    SYNIL_TEST_REWARD="${SYNIL_TEST_REWARD}"
    SYNIL_TEST_DEMOS="${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos")
  add_dependencies(test_synil_reward_annotate_cli synil_reward_annotate synil_score
    synil_test_reward)
  # The D4RL pipeline end to end on a tiny profile (test/data/tiny_d4rl.yaml): full tier only,
  # as test_synil_pipeline.
  catkin_add_executable_with_gtest(test_d4rl_pipeline test/unit/test_d4rl_pipeline.cpp
    EXCLUDE_FROM_ALL)
  add_dependencies(tests test_d4rl_pipeline)
  target_link_libraries(test_d4rl_pipeline synil_data synil_learning gtest_main)
  target_compile_definitions(test_d4rl_pipeline PRIVATE ${SYNIL_TEST_DEFINITIONS}
    SYNIL_PIPELINE_BIN="$<TARGET_FILE:synil_pipeline>")
  catkin_run_tests_target(end_to_end test_d4rl_pipeline gtest-test_d4rl_pipeline.xml
    COMMAND "$<TARGET_FILE:test_d4rl_pipeline> --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/gtest-test_d4rl_pipeline.xml"
    DEPENDENCIES test_d4rl_pipeline)
  add_dependencies(test_d4rl_pipeline synil_pipeline synil_make_d4rl synil_score
    synil_train_reward synil_train_policy synil_evaluate synil_reward_correlation)
  synil_add_unit_test(test_synil_validate_cli synil_data)
  add_dependencies(test_synil_validate_cli synil_validate synil_convert)
  target_compile_definitions(test_synil_validate_cli PRIVATE
    SYNIL_VALIDATE_BIN="$<TARGET_FILE:synil_validate>"
    SYNIL_PEER_SCORES_BIN="$<TARGET_FILE:synil_peer_scores>")
  add_dependencies(test_synil_validate_cli synil_peer_scores)
  synil_add_unit_test(test_synil_curate_cli synil_data synil_io)
  add_dependencies(test_synil_curate_cli synil_curate synil_convert)
  target_compile_definitions(test_synil_curate_cli PRIVATE
    SYNIL_CURATE_BIN="$<TARGET_FILE:synil_curate>")
  synil_add_unit_test(test_synil_peer_scores_cli synil_data)
  target_compile_definitions(test_synil_peer_scores_cli PRIVATE
    SYNIL_PEER_SCORES_BIN="$<TARGET_FILE:synil_peer_scores>")
  add_dependencies(test_synil_peer_scores_cli synil_peer_scores)
  synil_add_unit_test(test_pusht_reward_tool synil_io synil_pusht_sim synil_pusht)
  target_sources(test_pusht_reward_tool PRIVATE src/tools/pusht_replay.cpp)
  target_include_directories(test_pusht_reward_tool PRIVATE src/tools)
  add_dependencies(test_pusht_reward_tool synil_pusht_reward)
  target_compile_definitions(test_pusht_reward_tool PRIVATE
    SYNIL_PUSHT_REWARD_BIN="$<TARGET_FILE:synil_pusht_reward>")
endif()
