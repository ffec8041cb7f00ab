add_library(irvic_learner STATIC
  actor_registry.cpp
  batcher.cpp
  checkpoints.cpp
  evaluator.cpp
  frozen_models.cpp
  learner.cpp
  metrics_log.cpp
  run_dir_lock.cpp
)
target_link_libraries(irvic_learner PUBLIC irvic_nn irvic_net irvic_wire spdlog::spdlog irvic_system)

add_executable(irvic-learner main.cpp)
target_link_libraries(irvic-learner PRIVATE irvic_learner irvic_actor CLI11::CLI11)
