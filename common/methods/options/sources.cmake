# The options method's files, by the library they go into (common/CMakeLists.txt).
list(APPEND IRVIC_METHOD_CONFIG_SOURCES
  ${method_dir}/options_config.cpp
)
list(APPEND IRVIC_METHOD_FORWARD_SOURCES
  ${method_dir}/option_agent_forward.cpp
)
list(APPEND IRVIC_METHOD_ACTOR_SOURCES
  ${method_dir}/option_actor_policy.cpp
  ${method_dir}/option_bonus_models.cpp
  ${method_dir}/options_entry.cpp
)
list(APPEND IRVIC_METHOD_LEARNER_SOURCES
  ${method_dir}/decoder_ensemble.cpp
  ${method_dir}/option_confusion.cpp
  ${method_dir}/option_discovery.cpp
  ${method_dir}/option_nets.cpp
  ${method_dir}/option_schedules.cpp
  ${method_dir}/options_learner_entry.cpp
  ${method_dir}/option_restarts.cpp
  ${method_dir}/random_network.cpp
)
