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
  src/walker.cpp
  src/trace_csv.cpp
  src/world_json.cpp)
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
