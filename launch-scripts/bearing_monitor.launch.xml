<!-- ROS 2 Jazzy launch file: bearing_sim and bearing_monitor with the project's parameter
     files. Run from the repository root (paths are relative to it):
       ros2 launch launch-scripts/bearing_monitor.launch.xml namespace:=/line1/pump3
     Both run with BEARING_NO_NETNS=1 (DDS on the machine's network, as every ROS 2 node;
     without it the nodes refuse to start outside launch-scripts/netns-run.sh). -->
<launch>
  <arg name="namespace" default="/line1/pump3"/>
  <executable cmd="target/release/bearing_sim --ros-args --params-file params/sim.yaml -r __ns:=$(var namespace)" output="screen">
    <env name="BEARING_NO_NETNS" value="1"/>
  </executable>
  <executable cmd="target/release/bearing_monitor --ros-args --params-file params/monitor.yaml -r __ns:=$(var namespace)" output="screen">
    <env name="BEARING_NO_NETNS" value="1"/>
  </executable>
</launch>
