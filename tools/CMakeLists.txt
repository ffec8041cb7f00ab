add_library(irvic_envcheck_lib STATIC envcheck/fixture_check.cpp)
target_link_libraries(irvic_envcheck_lib PUBLIC irvic_env nlohmann_json::nlohmann_json)

add_executable(irvic-envcheck envcheck/main.cpp)
target_link_libraries(irvic-envcheck PRIVATE irvic_envcheck_lib CLI11::CLI11)

add_executable(irvic-bench-env bench/bench_env.cpp)
target_link_libraries(irvic-bench-env PRIVATE irvic_env CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(irvic-envdemo envdemo/main.cpp)
target_link_libraries(irvic-envdemo PRIVATE irvic_env CLI11::CLI11)

add_executable(irvic-stats stats/main.cpp)
target_link_libraries(irvic-stats PRIVATE irvic_net irvic_wire nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(irvic-bench-runtime bench/bench_runtime.cpp)
target_link_libraries(irvic-bench-runtime PRIVATE irvic_learner irvic_actor CLI11::CLI11 nlohmann_json::nlohmann_json)

# The heatmap tool's cell maps and doorway statistics (no torch), and its measurements.
add_library(irvic_heatmap_cells STATIC heatmap/bootstrap.cpp heatmap/cell_map.cpp heatmap/expectations.cpp)
target_link_libraries(irvic_heatmap_cells PUBLIC irvic_env nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)
add_library(irvic_heatmap_lib STATIC heatmap/map_geometry.cpp heatmap/option_episodes.cpp heatmap/option_model.cpp)
target_link_libraries(irvic_heatmap_lib PUBLIC irvic_heatmap_cells irvic_learner)
target_precompile_headers(irvic_heatmap_lib PRIVATE <torch/torch.h>)

add_executable(irvic-heatmap heatmap/main.cpp)
target_link_libraries(irvic-heatmap PRIVATE irvic_heatmap_lib CLI11::CLI11)

add_executable(irvic-evaluate evaluate/main.cpp)
target_link_libraries(irvic-evaluate PRIVATE irvic_learner irvic_actor CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(irvic-experiment experiment/main.cpp)
target_link_libraries(irvic-experiment PRIVATE irvic_config CLI11::CLI11)

add_executable(irvic-keygen keygen/main.cpp)
target_link_libraries(irvic-keygen PRIVATE irvic_net CLI11::CLI11)

add_executable(irvic-bonus-map bonus_map/main.cpp)
target_link_libraries(irvic-bonus-map PRIVATE irvic_learner CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(irvic-hello-flood fault/hello_flood.cpp)
target_link_libraries(irvic-hello-flood PRIVATE irvic_net irvic_wire CLI11::CLI11)

add_executable(irvic-dashboard dashboard/main.cpp)
target_link_libraries(irvic-dashboard PRIVATE irvic_live spdlog::spdlog CLI11::CLI11)
