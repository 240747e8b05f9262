ocelot_add_plugin(euler SOURCES euler.cpp LIBRARIES ocelot_integrator_common)
