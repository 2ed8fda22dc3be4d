# gaitgen::world: the Bullet hexapod world (URDF loader, multibody builder, leg IK, walker, gait
# measures) and the JSON form of its results. Depends on core and io; nothing depends on it but
# the app, the robustness suite, the benchmarks and the tests.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)

# No imported targets for Bullet. CMake's FindBullet gives absolute paths; Bullet's own config
# gives them relative to its root.
if(IS_ABSOLUTE "${BULLET_INCLUDE_DIR}")
  set(GAITGEN_BULLET_INCLUDE "${BULLET_INCLUDE_DIR}")
else()
  set(GAITGEN_BULLET_INCLUDE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")
endif()

add_library(gaitgen_world
  src/robot_model.cpp
  src/multibody.cpp
  src/leg_kinematics.cpp
  src/leg_stepper.cpp
  src/gait_monitor.cpp
  src/leg_loss.cpp
  src/walker.cpp
  src/servo_row.cpp
  src/world_solver.cpp
  src/trace_csv.cpp
  src/replay.cpp
  src/world_json.cpp
  src/accuracy.cpp)
add_library(gaitgen::world ALIAS gaitgen_world)
set_target_properties(gaitgen_world PROPERTIES EXPORT_NAME world)
target_include_directories(gaitgen_world PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# multibody.hpp, a public header, includes Bullet's.
target_include_directories(gaitgen_world SYSTEM PUBLIC ${GAITGEN_BULLET_INCLUDE})
target_compile_definitions(gaitgen_world PUBLIC ${BULLET_DEFINITIONS})
target_link_libraries(gaitgen_world
  PUBLIC gaitgen::core gaitgen::io ${BULLET_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model fmt::fmt $<BUILD_INTERFACE:gaitgen_warnings>)

# The replay (replay.hpp) inlines three.js from Debian's libjs-three and the player script; both are
# compiled in as strings. Without libjs-three a replay says it is not available.
find_file(GAITGEN_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(GAITGEN_THREE_JS)
  set(embed_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
  foreach(js three_js replay_player_js)
    if(js STREQUAL "three_js")
      set(input ${GAITGEN_THREE_JS})
      set(symbol kGaitgenThreeJs)
    else()
      set(input ${CMAKE_CURRENT_SOURCE_DIR}/src/replay_player.js)
      set(symbol kGaitgenReplayPlayerJs)
    endif()
    add_custom_command(OUTPUT ${embed_dir}/${js}.cpp
      COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUT=${embed_dir}/${js}.cpp -DNAME=${symbol}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/src/embed_js.cmake
      DEPENDS ${input} ${CMAKE_CURRENT_SOURCE_DIR}/src/embed_js.cmake
      COMMENT "Inlining ${js}")
    target_sources(gaitgen_world PRIVATE ${embed_dir}/${js}.cpp)
  endforeach()
  target_compile_definitions(gaitgen_world PRIVATE GAITGEN_HAVE_THREE_JS=1)
else()
  message(STATUS "three.js not found (Debian package libjs-three): replays will say they are not available")
endif()
