# Walking tasks (costs): contact_centroid, com_velocity, frame_orientation,
# force_regularization, joint_regularization, swing_height, foot_yaw,
# point_velocity_control, base_angular_velocity.
ocelot_add_plugin(walking_tasks
  SOURCES tasks.cpp task_functions.cpp task_component.cpp linear_tasks.cpp rotation_tasks.cpp
          motion_tasks.cpp
  LIBRARIES ocelot_walking ocelot_robot)
