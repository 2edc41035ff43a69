# diagnostic_aggregator analyzers for a plant of bearing monitors, one machine per namespace.
# Each monitor names a channel's /diagnostics status `bearing_monitor: <namespace>/<channel>`
# (e.g. `bearing_monitor: /plant/m1/ch03`), so one GenericAnalyzer per machine groups that
# machine's channels under /Plant/<machine> on /diagnostics_agg (rqt_robot_monitor shows the tree;
# a machine is as bad as its worst channel). On a ROS 2 Jazzy install:
#   sudo apt install ros-jazzy-diagnostic-aggregator
#   ros2 run diagnostic_aggregator aggregator_node --ros-args --params-file params/diagnostic_aggregator.yaml
# Add one block per machine (its namespace after `bearing_monitor: `); `path` is its display name.
analyzers:
  ros__parameters:
    path: Plant
    m1:
      type: diagnostic_aggregator/GenericAnalyzer
      path: m1
      startswith: [ 'bearing_monitor: /plant/m1/' ]
    m2:
      type: diagnostic_aggregator/GenericAnalyzer
      path: m2
      startswith: [ 'bearing_monitor: /plant/m2/' ]
    m3:
      type: diagnostic_aggregator/GenericAnalyzer
      path: m3
      startswith: [ 'bearing_monitor: /plant/m3/' ]
    m4:
      type: diagnostic_aggregator/GenericAnalyzer
      path: m4
      startswith: [ 'bearing_monitor: /plant/m4/' ]
