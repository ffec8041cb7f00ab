add_library(irvic_actor STATIC actor.cpp parameter_inbox.cpp)
target_link_libraries(irvic_actor PUBLIC irvic_sampling irvic_net irvic_wire spdlog::spdlog irvic_system)

add_executable(irvic-actor main.cpp)
target_link_libraries(irvic-actor PRIVATE irvic_actor CLI11::CLI11)
