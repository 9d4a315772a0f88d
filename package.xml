<?xml version="1.0"?>
<!-- SPDX-License-Identifier: MIT -->
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>sawtooth_twin</name>
  <version>0.1.0</version>
  <description>Digital twin of a horizontally shaken granular ratchet (sawtooth channel): a numba
    molecular-dynamics engine with an rclpy node.</description>
  <maintainer email="team@sawtooth-twin.invalid">sawtooth_twin developers</maintainer>
  <license>MIT</license>

  <!-- ROS 2 packages (Jazzy): the node, its messages, the launch file -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>simulation_interfaces</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <!-- Python packages, by their rosdep keys (rosdistro's rosdep/python.yaml). numba brings
       llvmlite, which the kernels also import; mcap-ros2-support is a pip key that brings mcap
       and, through it, zstandard and lz4 (its chunk compressors, which the recording reader
       also calls itself). rerun-sdk, dask, distributed and threadpoolctl have no
       rosdep key: they are optional (sawtooth_twin/dependencies.py), pinned in
       requirements.txt. -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-rosbags-pip</test_depend>
  <test_depend>python3-ruff-pip</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
