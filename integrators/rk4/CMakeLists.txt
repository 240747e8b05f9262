ocelot_add_plugin(rk4 SOURCES rk4.cpp LIBRARIES ocelot_integrator_common)
