# Floor 1: env core (plain C++, no torch, no protobuf, no zmq), rollout data,
# networking (the only zmq). Floor 2: config and wire codecs (protobuf).
# Floor 3: the actors' forwards, policies and bonus models (Eigen, no torch),
# then models and learners (torch; each method's validation is floor 2).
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

# Each method folder lists its files in sources.cmake, by the library they
# go into (method_list.h is the list of methods).
foreach(list IRVIC_METHOD_CONFIG_SOURCES IRVIC_METHOD_FORWARD_SOURCES IRVIC_METHOD_ACTOR_SOURCES
        IRVIC_METHOD_LEARNER_SOURCES)
  set(${list} "")
endforeach()
file(GLOB IRVIC_METHOD_SOURCE_LISTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/methods/*/sources.cmake")
foreach(method_sources ${IRVIC_METHOD_SOURCE_LISTS})
  get_filename_component(method_dir "${method_sources}" DIRECTORY)
  file(RELATIVE_PATH method_dir "${CMAKE_CURRENT_SOURCE_DIR}" "${method_dir}")
  include("${method_sources}")
endforeach()

# The torch-free half of every method folder: its config validation.
add_library(irvic_method_configs STATIC
  methods/method_configs.cpp
  ${IRVIC_METHOD_CONFIG_SOURCES}
)
target_link_libraries(irvic_method_configs PUBLIC irvic_env irvic_proto)

add_library(irvic_config STATIC config/experiment.cpp config/run_config.cpp)
target_link_libraries(irvic_config PUBLIC irvic_env irvic_proto irvic_method_configs)

add_library(irvic_wire STATIC
  wire/checkpoint_codec.cpp
  wire/envelope.cpp
  wire/frozen_model_codec.cpp
  wire/parameters_codec.cpp
  wire/rollout_codec.cpp
  wire/tensor_codec.cpp
)
target_link_libraries(irvic_wire PUBLIC irvic_rollout irvic_proto PRIVATE ZLIB::ZLIB)

# The torch-free parts of the exploration bonus.
add_library(irvic_bonus STATIC
  bonus/exploration_bonus.cpp
  bonus/frozen_model.cpp
  bonus/heuristic_cells.cpp
  bonus/memoized_bonus.cpp
  bonus/visit_counts.cpp
)
target_link_libraries(irvic_bonus PUBLIC irvic_env irvic_rollout irvic_proto)

# The actors' forward passes in Eigen (torch-free): the layers, and each
# method's actor network beside its torch module.
add_library(irvic_inference STATIC inference/action_sampling.cpp inference/blas_threads.cpp inference/conv_trunk.cpp inference/layers.cpp
  ${IRVIC_METHOD_FORWARD_SOURCES}
)
target_link_libraries(irvic_inference PUBLIC irvic_env Eigen3::Eigen ${CMAKE_DL_LIBS} PRIVATE BLAS::BLAS)

# The network pieces every method builds from (torch).
add_library(irvic_models STATIC
  models/conv_trunk.cpp
  models/flat_parameters.cpp
  models/gru.cpp
  models/gru_sequence.cpp
  models/init.cpp
  models/observation.cpp
  models/option_measures.cpp
  models/threads.cpp
)
target_link_libraries(irvic_models PUBLIC irvic_env irvic_inference "${TORCH_LIBRARIES}")
target_precompile_headers(irvic_models PRIVATE <torch/torch.h>)

# The actors' side of every method, torch-free: the interface, the registry,
# and in each method folder its actor policy, registry entry and the transfer
# bonus its artifact serves (on the Eigen forwards above).
add_library(irvic_method_actors STATIC
  methods/method.cpp
  methods/registry.cpp
  ${IRVIC_METHOD_ACTOR_SOURCES}
)
target_link_libraries(irvic_method_actors PUBLIC irvic_inference irvic_config irvic_rollout irvic_bonus)

# The learners' side (torch): the learner registry and the shared A2C pieces,
# then in each method folder its networks, learner and learner entry.
add_library(irvic_methods STATIC
  methods/a2c.cpp
  methods/learner_registry.cpp
  methods/goal/goal_a2c.cpp
  ${IRVIC_METHOD_LEARNER_SOURCES}
)
target_link_libraries(irvic_methods PUBLIC irvic_models irvic_method_actors PRIVATE nlohmann_json::nlohmann_json)
target_precompile_headers(irvic_methods PRIVATE <torch/torch.h>)

# Envs + actor policy + rollout: how every process samples (no torch).
add_library(irvic_sampling STATIC sampling/rollout_recorder.cpp sampling/sampler.cpp)
target_link_libraries(irvic_sampling PUBLIC irvic_method_actors irvic_env irvic_rollout irvic_config)
