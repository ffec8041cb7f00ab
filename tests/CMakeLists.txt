include(GoogleTest)

add_executable(irvic_env_tests
  env/ascii_map_test.cpp
  env/cell_test.cpp
  env/encoding_test.cpp
  env/env_test.cpp
  env/generator_test.cpp
  env/gridworld_test.cpp
  env/layout_sets_test.cpp
  env/random_test.cpp
  env/vector_env_test.cpp
  env/view_test.cpp
  tools/bootstrap_test.cpp
  tools/cell_map_test.cpp
  tools/expectations_test.cpp
)
target_link_libraries(irvic_env_tests PRIVATE irvic_env irvic_heatmap_cells GTest::gtest GTest::gtest_main)

add_executable(irvic_bonus_tests bonus/exploration_bonus_test.cpp bonus/memoized_bonus_test.cpp)
target_link_libraries(irvic_bonus_tests PRIVATE irvic_bonus GTest::gtest GTest::gtest_main)
gtest_discover_tests(irvic_bonus_tests DISCOVERY_TIMEOUT 60)
gtest_discover_tests(irvic_env_tests DISCOVERY_TIMEOUT 60)

# Fixture-based checks need shared/fixtures/minigrid beside the checkout.
if(EXISTS "${IRVIC_FIXTURES_DIR}/FORMAT.md")
  add_executable(irvic_envcheck_tests tools/envcheck_test.cpp)
  target_link_libraries(irvic_envcheck_tests PRIVATE irvic_envcheck_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(irvic_envcheck_tests PRIVATE IRVIC_FIXTURES_DIR="${IRVIC_FIXTURES_DIR}")
  gtest_discover_tests(irvic_envcheck_tests DISCOVERY_TIMEOUT 60)

  add_test(NAME envcheck.all_fixtures COMMAND irvic-envcheck --quiet "${IRVIC_FIXTURES_DIR}")
  set_tests_properties(envcheck.all_fixtures PROPERTIES PASS_REGULAR_EXPRESSION " passed, 0 failed")
elseif(IRVIC_REQUIRE_FIXTURES)
  message(FATAL_ERROR "MiniGrid fixtures not found at ${IRVIC_FIXTURES_DIR} (set IRVIC_FIXTURES_DIR)")
else()
  message(WARNING "MiniGrid fixtures not found at ${IRVIC_FIXTURES_DIR}: the fixture checks are not registered")
endif()

add_executable(irvic_net_tests net/curve_test.cpp net/shared_parameters_test.cpp net/bind_test.cpp)
target_link_libraries(irvic_net_tests PRIVATE irvic_net GTest::gtest GTest::gtest_main)
gtest_discover_tests(irvic_net_tests DISCOVERY_TIMEOUT 60)

add_executable(irvic_inference_tests inference/action_sampling_test.cpp)
target_link_libraries(irvic_inference_tests PRIVATE irvic_inference GTest::gtest GTest::gtest_main)
gtest_discover_tests(irvic_inference_tests DISCOVERY_TIMEOUT 60)

add_executable(irvic_runtime_tests
  config/experiment_test.cpp
  config/run_config_test.cpp
  wire/codec_test.cpp
  learner/actor_registry_test.cpp
  learner/rollout_queue_test.cpp
)
target_link_libraries(irvic_runtime_tests PRIVATE irvic_config irvic_wire irvic_learner_pipeline GTest::gtest
  GTest::gtest_main)
target_compile_definitions(irvic_runtime_tests PRIVATE IRVIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(irvic_runtime_tests DISCOVERY_TIMEOUT 60)

# The live view: its history, Prometheus text and HTTP server (no torch, no learner).
add_executable(irvic_live_tests learner/live_view_test.cpp)
target_link_libraries(irvic_live_tests PRIVATE irvic_live PkgConfig::HTTPLIB LibLZMA::LibLZMA GTest::gtest GTest::gtest_main)
gtest_discover_tests(irvic_live_tests DISCOVERY_TIMEOUT 60)

# A method's tests are its folder's (tests/methods/<method>/): a new method adds
# no line here.
file(GLOB IRVIC_METHOD_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/methods/*/*_test.cpp")
add_executable(irvic_torch_tests
  ${IRVIC_METHOD_TESTS}
  learner/frozen_model_test.cpp
  methods/a2c_test.cpp
  methods/registry_test.cpp
  models/option_measures_test.cpp
  models/models_test.cpp
  learner/recompute_test.cpp
  learner/merged_option_test.cpp
  learner/method_resume_test.cpp
  learner/data_parallel_test.cpp
  learner/entropy_loss_test.cpp
  learner/evaluator_test.cpp
  learner/evaluation_schedule_test.cpp
  learner/bad_input_test.cpp
  learner/learner_start_test.cpp
  learner/run_dir_files_test.cpp
  learner/learner_parts_test.cpp
  learner/actor_service_test.cpp
  learner/liveness_test.cpp
  actor/shared_memory_fallback_test.cpp
  actor/actor_refusal_test.cpp
  actor/parameter_inbox_test.cpp
  sampling/sampler_test.cpp
)
target_link_libraries(irvic_torch_tests PRIVATE irvic_learner irvic_actor GTest::gtest GTest::gtest_main)
target_precompile_headers(irvic_torch_tests PRIVATE <torch/torch.h>)
gtest_discover_tests(irvic_torch_tests DISCOVERY_TIMEOUT 120)

# End-to-end tests with real learner and actor processes.
add_executable(irvic_integration_tests integration/runtime_test.cpp integration/options_test.cpp integration/process_test.cpp
  integration/transfer_test.cpp)
target_link_libraries(irvic_integration_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(irvic_integration_tests PRIVATE "${PROJECT_SOURCE_DIR}")
target_compile_definitions(irvic_integration_tests PRIVATE
  IRVIC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" IRVIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(irvic_integration_tests irvic-learner irvic-actor irvic-stats irvic-heatmap irvic-evaluate
  irvic-keygen)
gtest_discover_tests(irvic_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 420 RUN_SERIAL TRUE)

# The study runner (tools/run_experiment.py) takes the committed manifests
# through irvic-experiment: each is sound, and each study's report comes out
# of its archived jobs (results/jobs/; nothing is run).
foreach(manifest paper ablation comparisons option_seeds)
  add_test(NAME runners.${manifest}_manifest_is_sound
    COMMAND irvic-experiment --manifest "${PROJECT_SOURCE_DIR}/configs/experiments/${manifest}.pbtxt"
      --root "${PROJECT_SOURCE_DIR}" --check)
  set_tests_properties(runners.${manifest}_manifest_is_sound PROPERTIES PASS_REGULAR_EXPRESSION ": sound \\(")
endforeach()
add_test(NAME runners.table1_report_from_the_archived_jobs
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" table1 --report-only
    --results "${CMAKE_CURRENT_BINARY_DIR}/transfer_report")
set_tests_properties(runners.table1_report_from_the_archived_jobs PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" PASS_REGULAR_EXPRESSION "wrote .*table1.md")
add_test(NAME runners.kappa_selection_report_from_the_archived_jobs
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" kappa --report-only
    --results "${CMAKE_CURRENT_BINARY_DIR}/kappa_report")
set_tests_properties(runners.kappa_selection_report_from_the_archived_jobs PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" PASS_REGULAR_EXPRESSION "wrote .*diayn-n6s25-matched-encoder.md")
# A sweep run naming one beta and one seed still reports every beta and seed
# that has archived jobs (it once rewrote the CSV with the betas named only).
add_test(NAME runners.beta_sweep_report_keeps_every_finished_beta
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" beta-sweep --report-only --betas 1e-4
    --seeds 1 --results "${CMAKE_CURRENT_BINARY_DIR}/beta_sweep_report")
set_tests_properties(runners.beta_sweep_report_keeps_every_finished_beta PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PASS_REGULAR_EXPRESSION "betas 0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-1, seeds 1-3")
add_test(NAME runners.ablation_report_from_the_archived_jobs
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" ablation --env n6s25 --method count
    --report-only --results "${CMAKE_CURRENT_BINARY_DIR}/ablation_report")
set_tests_properties(runners.ablation_report_from_the_archived_jobs PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" PASS_REGULAR_EXPRESSION "wrote .*n6s25-count.md")

add_test(NAME runners.option_seeds_report_from_the_archived_rows
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" option-seeds --report-only
    confirm-round2-529cc97 --results "${CMAKE_CURRENT_BINARY_DIR}/option_seeds_report")
set_tests_properties(runners.option_seeds_report_from_the_archived_rows PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PASS_REGULAR_EXPRESSION "12 of 20 in range, Clopper-Pearson 95% \\[0.36, 0.81\\]")
add_test(NAME runners.comparison_report_from_the_archived_jobs
  COMMAND /usr/bin/python3 "${PROJECT_SOURCE_DIR}/tools/run_experiment.py" comparison --report-only
    --results "${CMAKE_CURRENT_BINARY_DIR}/comparison_report")
set_tests_properties(runners.comparison_report_from_the_archived_jobs PROPERTIES
  ENVIRONMENT "IRVIC_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" PASS_REGULAR_EXPRESSION "wrote .*data-parallel-n2s4.md")
# The study runner's arithmetic: rates over seeds, curriculum paths, ablation rows, comparison summaries.
add_test(NAME tools.study_runner_arithmetic
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/tools/experiments_test.py")

# The learner and its actors in separate network namespaces over a veth pair,
# CURVE on, the link cut for 10 s mid-run. Needs root: skipped (77) without.
add_test(NAME netns.learner_and_actors_in_separate_namespaces
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/integration/netns_test.sh" "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    "${PROJECT_SOURCE_DIR}")
set_tests_properties(netns.learner_and_actors_in_separate_namespaces PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# deploy/slurm/irvic.sbatch and irvic_data_parallel.sbatch on a single-node SLURM the test configures and
# starts itself. Needs root and Debian's SLURM + munge: skipped (77) without.
add_test(NAME slurm.sbatch_runs_learner_and_actors_restarts_a_dead_one_and_runs_data_parallel_learners
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/integration/slurm_test.sh" "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    "${PROJECT_SOURCE_DIR}")
set_tests_properties(slurm.sbatch_runs_learner_and_actors_restarts_a_dead_one_and_runs_data_parallel_learners PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# The live view with real clients: Prometheus scrapes a run, Chromium reads its page
# (screenshot: build/test-artifacts/live_view.png), idle connections and bad requests.
add_test(NAME live_view.prometheus_scrapes_and_chromium_reads_a_running_learner
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/integration/live_view_test.sh" "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}/test-artifacts")
set_tests_properties(live_view.prometheus_scrapes_and_chromium_reads_a_running_learner PROPERTIES
  TIMEOUT 300 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "live_view_test: passed")

# Actors run without LibTorch (small, quick to start): the actor binary must
# not link it, nor Gloo.
add_test(NAME ActorBinaryLinksNoTorch
  COMMAND sh -c "ldd \"$1\" > /dev/null && ! ldd \"$1\" | grep -E 'libtorch|libc10|libgloo'" sh $<TARGET_FILE:irvic-actor>)
