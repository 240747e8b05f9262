ocelot_add_plugin(theta SOURCES theta.cpp LIBRARIES ocelot_integrator_common)
