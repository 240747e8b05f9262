# oneTBB (Debian libtbb-dev) evaluates the knots in parallel.
find_package(TBB REQUIRED CONFIG)
ocelot_add_plugin(multiple_shooting SOURCES multiple_shooting.cpp LIBRARIES TBB::tbb)
