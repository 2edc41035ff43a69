# Interface package for the bearing_monitor nodes. The message definitions are the
# repository's top-level msg/*.msg (one place for every layout; the Rust crate's build.rs
# reads the same files), referenced here as <absolute base>:<relative path> tuples.
cmake_minimum_required(VERSION 3.16)
project(bearing_monitor_msgs C CXX)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)

get_filename_component(BEARING_MSG_BASE "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(BEARING_MESSAGES
  VibrationBatch
  ShaftSpeed
  FaultSeverity
  DiagnosticSpectrum
  TachometerPulses
  ConditionTrend
)
set(BEARING_INTERFACE_FILES "")
foreach(_msg ${BEARING_MESSAGES})
  list(APPEND BEARING_INTERFACE_FILES "${BEARING_MSG_BASE}:msg/${_msg}.msg")
endforeach()

rosidl_generate_interfaces(${PROJECT_NAME}
  ${BEARING_INTERFACE_FILES}
  DEPENDENCIES std_msgs builtin_interfaces
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
