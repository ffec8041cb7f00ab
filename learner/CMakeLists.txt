# The learner's torch-free parts: actors, credits and the rollout queue
# (unit-tested without a model or a socket).
add_library(irvic_learner_pipeline STATIC
  actor_registry.cpp
  rollout_queue.cpp
)
target_link_libraries(irvic_learner_pipeline PUBLIC irvic_wire irvic_config)

# The live view (torch-free): the HTTP server, its page, Prometheus text and
# the metrics history it serves; the page is learner/live/page.html, compiled in.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/live/page.html IRVIC_LIVE_PAGE)
configure_file(live/live_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/live/page.html)
add_library(irvic_live STATIC
  live/live_server.cpp
  live/live_stats.cpp
  live/metrics_history.cpp
  live/prometheus_text.cpp
  live/run_catalog.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/live_page.cpp
)
target_link_libraries(irvic_live PUBLIC irvic_wire irvic_system nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB spdlog::spdlog LibLZMA::LibLZMA)

add_library(irvic_learner STATIC
  actor_service.cpp
  batcher.cpp
  checkpoint_schedule.cpp
  checkpoint_writer.cpp
  checkpoints.cpp
  data_parallel/gloo_group.cpp
  data_parallel/rank_agreement.cpp
  evaluation_schedule.cpp
  evaluator.cpp
  frozen_models.cpp
  learner.cpp
  learner_checkpoints.cpp
  line_files.cpp
  metrics_log.cpp
  run_dir_lock.cpp
  run_directory.cpp
  training_progress.cpp
)
target_link_libraries(irvic_learner PUBLIC irvic_live irvic_learner_pipeline irvic_methods irvic_sampling irvic_net irvic_wire spdlog::spdlog
  irvic_system PRIVATE nlohmann_json::nlohmann_json)
# c10d's Gloo backend is declared only under this definition.
set_source_files_properties(data_parallel/gloo_group.cpp PROPERTIES COMPILE_DEFINITIONS USE_C10D_GLOO)
target_include_directories(irvic_learner PRIVATE ${GLOO_INCLUDE_DIR})
target_link_libraries(irvic_learner PRIVATE ${GLOO_LIBRARY})

add_executable(irvic-learner main.cpp)
target_link_libraries(irvic-learner PRIVATE irvic_learner irvic_actor CLI11::CLI11)
