# Receding-horizon hooks of the walking planner: walking_steps (the step state
# machine that moves the centroid reference at each touch-down).
ocelot_add_plugin(walking_hooks
  SOURCES plugin.cpp walking_steps.cpp
  LIBRARIES ocelot_walking)
# A missing symbol should fail the link, not the plugin load.
target_link_options(ocelot_walking_hooks PRIVATE -Wl,--no-undefined)
