# Walking surfaces (flat_ground, slope, smooth_step), the contact parametrization
# (contact_points) and the centroidal dynamics (centroidal_momentum).
ocelot_add_plugin(walking_contacts
  SOURCES plugin.cpp surfaces.cpp common.cpp contact_points.cpp centroidal.cpp
  LIBRARIES ocelot_walking ocelot_robot)
