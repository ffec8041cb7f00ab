# Env core: plain C++, no torch, no protobuf, no zmq.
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
