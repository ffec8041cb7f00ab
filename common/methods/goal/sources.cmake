# The goal method's files, by the library they go into (common/CMakeLists.txt).
list(APPEND IRVIC_METHOD_CONFIG_SOURCES
  ${method_dir}/goal_config.cpp
)
list(APPEND IRVIC_METHOD_FORWARD_SOURCES
  ${method_dir}/goal_policy_forward.cpp
)
list(APPEND IRVIC_METHOD_ACTOR_SOURCES
  ${method_dir}/goal_actor_policy.cpp
  ${method_dir}/goal_entry.cpp
)
list(APPEND IRVIC_METHOD_LEARNER_SOURCES
  ${method_dir}/goal_learner_entry.cpp
  ${method_dir}/goal_policy_net.cpp
)
