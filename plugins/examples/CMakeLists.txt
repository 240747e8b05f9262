ocelot_add_plugin(examples SOURCES examples.cpp)
