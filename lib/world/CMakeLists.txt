# gaitgen::world: the Bullet hexapod world (URDF loader, multibody builder, leg IK, walker, gait
# measures) and the JSON form of its results. Depends on core and io; nothing depends on it but
# the app, the robustness suite, the benchmarks and the tests.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)

# Bullet's config gives paths relative to its root.
set(GAITGEN_BULLET_INCLUDE "${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}")

add_library(gaitgen_world
  src/robot_model.cpp
  src/multibody.cpp
  src/leg_kinematics.cpp
  src/leg_stepper.cpp
  src/gait_monitor.cpp
  src/leg_loss.cpp
  src/walker.cpp
  src/trace_csv.cpp
  # The world's JSON lives with io's JSON but needs the world's types, so it is built here
  # (io itself stays free of Bullet).
  ${PROJECT_SOURCE_DIR}/lib/io/src/world_json.cpp)
add_library(gaitgen::world ALIAS gaitgen_world)
target_include_directories(gaitgen_world PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(gaitgen_world SYSTEM PUBLIC ${GAITGEN_BULLET_INCLUDE})
target_compile_definitions(gaitgen_world PUBLIC ${BULLET_DEFINITIONS}
  PRIVATE GAITGEN_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(gaitgen_world
  PUBLIC gaitgen::core gaitgen::io ${BULLET_LIBRARIES}
  PRIVATE urdfdom::urdfdom_model fmt::fmt gaitgen_warnings)
