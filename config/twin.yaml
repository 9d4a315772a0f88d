# SPDX-License-Identifier: MIT
# Parameters of the twin node (twin_node --ros-args --params-file config/twin.yaml).
# Ranges and descriptions: sawtooth_twin/ros/parameters.py (PARAMETERS), the README's table, and
# `ros2 param describe`.
# Integers are accepted for the float parameters (duration: 5 is 5.0).
/**:
  ros__parameters:
    scene: standard            # a file, or the name of one in config/scenes (read only)
    publish_rate: 30.0         # frames per simulated second [Hz]
    real_time_factor: 1.0      # 1: paced to the wall clock; 0: as fast as it can
    record: ""                 # MCAP file to record to; empty: none (read only)
    overwrite: false           # replace an existing recording (read only)
    duration: 0.0              # simulated seconds, then close the recording and exit 0; 0: unbounded
    amplitude: 0.0075          # initial drive amplitude [m]
    frequency: 5.0             # initial drive frequency [Hz]
    drift_window: 5.0          # seconds averaged by drift_speed [s]
    frame_id: channel          # frame of poses, clouds and markers; one per rig (read only)
    start_paused: false        # true: built, then wait for a play or a step (read only)
