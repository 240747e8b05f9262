ocelot_add_plugin(basic SOURCES basic.cpp)
