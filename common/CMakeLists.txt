# Floor 1: env core (plain C++, no torch, no protobuf, no zmq), rollout data,
# networking (the only zmq). Floor 2: config and wire codecs (protobuf).
# Floor 3: models and methods (torch).
set(IRVIC_MAZE15_MAP "${PROJECT_SOURCE_DIR}/configs/maps/maze15.txt")
file(READ "${IRVIC_MAZE15_MAP}" IRVIC_MAZE15_TEXT)
configure_file(env/maze15.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/maze15.cpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${IRVIC_MAZE15_MAP}")

add_library(irvic_env STATIC
  env/ascii_map.cpp
  env/cell.cpp
  env/encoding.cpp
  env/env.cpp
  env/env_spec.cpp
  env/four_rooms.cpp
  env/grid.cpp
  env/gridworld.cpp
  env/layout_sets.cpp
  env/multiroom.cpp
  env/placement.cpp
  env/random.cpp
  env/render.cpp
  env/vector_env.cpp
  env/view.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/maze15.cpp"
)
target_include_directories(irvic_env PUBLIC "${PROJECT_SOURCE_DIR}")

add_library(irvic_rollout STATIC rollout/rollout.cpp)
target_include_directories(irvic_rollout PUBLIC "${PROJECT_SOURCE_DIR}")

add_library(irvic_system STATIC system/allocator.cpp)
target_include_directories(irvic_system PUBLIC "${PROJECT_SOURCE_DIR}")

add_library(irvic_net STATIC net/context.cpp net/curve_keys.cpp net/handshake_monitor.cpp net/shared_parameters.cpp
  net/sockets.cpp
  net/zap_authenticator.cpp)
target_include_directories(irvic_net PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(irvic_net PRIVATE cppzmq)

add_library(irvic_config STATIC config/experiment.cpp config/run_config.cpp)
target_link_libraries(irvic_config PUBLIC irvic_env irvic_proto)

add_library(irvic_wire STATIC
  wire/checkpoint_codec.cpp
  wire/envelope.cpp
  wire/frozen_model_codec.cpp
  wire/parameters_codec.cpp
  wire/rollout_codec.cpp
  wire/tensor_codec.cpp
)
target_link_libraries(irvic_wire PUBLIC irvic_rollout irvic_proto)

# The torch-free parts of the exploration bonus.
add_library(irvic_bonus STATIC
  bonus/exploration_bonus.cpp
  bonus/frozen_model.cpp
  bonus/heuristic_cells.cpp
  bonus/memoized_bonus.cpp
  bonus/visit_counts.cpp
)
target_link_libraries(irvic_bonus PUBLIC irvic_env irvic_rollout irvic_proto)

add_library(irvic_nn STATIC
  bonus/infobot_bonus.cpp
  bonus/option_bonus_models.cpp
  models/conv_trunk.cpp
  models/flat_parameters.cpp
  models/goal_policy_net.cpp
  models/infobot_net.cpp
  models/gru.cpp
  models/init.cpp
  models/observation.cpp
  models/option_measures.cpp
  models/option_nets.cpp
  models/threads.cpp
  methods/a2c.cpp
  methods/goal_a2c.cpp
  methods/infobot.cpp
  methods/method.cpp
  methods/option_discovery.cpp
  methods/option_schedules.cpp
)
target_link_libraries(irvic_nn PUBLIC irvic_config irvic_rollout irvic_bonus "${TORCH_LIBRARIES}")
target_precompile_headers(irvic_nn PRIVATE <torch/torch.h>)

# Envs + actor policy + rollout: how every process samples (torch only through irvic_nn).
add_library(irvic_sampling STATIC sampling/rollout_recorder.cpp sampling/sampler.cpp)
target_link_libraries(irvic_sampling PUBLIC irvic_nn irvic_env irvic_rollout irvic_config)
