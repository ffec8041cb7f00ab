# The infobot method's files, by the library they go into (common/CMakeLists.txt).
list(APPEND IRVIC_METHOD_CONFIG_SOURCES
  ${method_dir}/infobot_config.cpp
)
list(APPEND IRVIC_METHOD_FORWARD_SOURCES
  ${method_dir}/infobot_forward.cpp
)
list(APPEND IRVIC_METHOD_ACTOR_SOURCES
  ${method_dir}/infobot_actor_policy.cpp
  ${method_dir}/infobot_bonus.cpp
  ${method_dir}/infobot_entry.cpp
)
list(APPEND IRVIC_METHOD_LEARNER_SOURCES
  ${method_dir}/infobot.cpp
  ${method_dir}/infobot_learner_entry.cpp
  ${method_dir}/infobot_net.cpp
)
