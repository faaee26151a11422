# The learning layer: the learning configuration, LibTorch learners, ARS, and their tests.

# learning: the learning configuration (YAML, no torch: the pipeline reads it), then LibTorch
# (docs/method.md §5–6). Torch stays out of public headers: only these TUs pay for it.
add_library(synil_learning_config
  src/learning/learning_config.cpp src/learning/reward_normalization.cpp)
target_link_libraries(synil_learning_config PUBLIC synil_core PRIVATE yaml-cpp)
add_library(synil_learning
  src/learning/progress.cpp src/learning/torch_util.cpp src/learning/version_string.cpp
  src/learning/reward_model.cpp src/learning/ssrr_trainer.cpp src/learning/transitions.cpp
  src/learning/policy.cpp src/learning/policy_actor.cpp src/learning/iql.cpp
  src/learning/awr_diagnostics.cpp src/learning/sac.cpp src/learning/sac_replay_buffer.cpp
  src/learning/sac_policy.cpp src/learning/optimizer_state.cpp)
target_include_directories(synil_learning SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(synil_learning PUBLIC synil_learning_config synil_core
  PRIVATE yaml-cpp ${TORCH_LIBRARIES})
add_dependencies(synil_learning synil_version)
# The behaviour-policy learner: ARS over linear policies, learning layer, Eigen only.
add_library(synil_ars src/learning/ars.cpp)
target_link_libraries(synil_ars PUBLIC synil_core)

# Data-parallel training: torch's c10d ProcessGroupGloo and TCPStore (in libtorch_cpu; the
# Gloo headers its header includes come from libgloo-dev), and --device for every torch path.
target_sources(synil_learning PRIVATE src/learning/data_parallel.cpp)
set_source_files_properties(src/learning/data_parallel.cpp PROPERTIES
  COMPILE_DEFINITIONS USE_C10D_GLOO)
# DemInf's `mutual_information`: the two β-VAEs (LibTorch, in synil_learning), then the KSG
# score over their encoder means (eval: synil_deminf).
target_sources(synil_learning PRIVATE src/learning/vae.cpp src/learning/bc_ensemble.cpp)
list(APPEND SYNIL_INSTALL_TARGETS synil_learning_config synil_learning synil_ars)
if(CATKIN_ENABLE_TESTING)
  synil_add_no_malloc_test(test_policy_act src/learning/policy_actor.cpp
    src/learning/version_string.cpp)
  foreach(t test_reward_model test_ssrr_fit test_iql test_reward_scale test_input_normalization
      test_sac test_compute_threads test_flat_parameters)
    synil_add_unit_test(${t} synil_data synil_learning ${TORCH_LIBRARIES})
    target_include_directories(${t} SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  endforeach()
  synil_add_unit_test(test_ars synil_ars)
  # Two processes on loopback against one (each tool run a few seconds).
  synil_add_unit_test(test_data_parallel synil_data synil_learning)
  target_compile_definitions(test_data_parallel PRIVATE
    SYNIL_TRAIN_POLICY_BIN="$<TARGET_FILE:synil_train_policy>"
    SYNIL_TRAIN_REWARD_BIN="$<TARGET_FILE:synil_train_reward>"
    SYNIL_TEST_DEMOS="${CMAKE_CURRENT_BINARY_DIR}/test_policy_demos")
  add_dependencies(test_data_parallel synil_train_policy synil_train_reward synil_test_policy)
  synil_add_unit_test(test_vae synil_learning)
endif()
