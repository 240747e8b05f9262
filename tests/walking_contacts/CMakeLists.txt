# Tests of the walking_contacts plugins (surfaces, contact_points, centroidal_momentum).
find_package(Threads REQUIRED)
# Plugins the test problems load (and the project's robot plugin when it is built).
set(walking_contacts_test_plugins ocelot_walking_contacts ocelot_basic ocelot_trapezoidal
  ocelot_multiple_shooting ocelot_ipopt)
if(TARGET ocelot_walking_robot)
  list(APPEND walking_contacts_test_plugins ocelot_walking_robot)
endif()
add_library(walking_contacts_test_support STATIC support.cpp)
target_link_libraries(walking_contacts_test_support PUBLIC ocelot_core ocelot_walking ocelot_robot
  GTest::gtest)
target_compile_definitions(walking_contacts_test_support PUBLIC
  OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(walking_contacts_tests
  test_surfaces.cpp
  test_contact_points.cpp
  test_centroidal.cpp
  test_examples.cpp)
target_link_libraries(walking_contacts_tests PRIVATE walking_contacts_test_support ocelot_core
  ocelot_walking ocelot_robot GTest::gtest_main)
add_dependencies(walking_contacts_tests ${walking_contacts_test_plugins})
gtest_discover_tests(walking_contacts_tests DISCOVERY_TIMEOUT 60)

# Separate binary: it interposes malloc.
add_executable(walking_contacts_alloc_tests test_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/common/malloc_interposer.cpp)
target_link_libraries(walking_contacts_alloc_tests PRIVATE walking_contacts_test_support
  ocelot_core ocelot_walking ocelot_robot GTest::gtest_main Threads::Threads)
add_dependencies(walking_contacts_alloc_tests ${walking_contacts_test_plugins})
gtest_discover_tests(walking_contacts_alloc_tests DISCOVERY_TIMEOUT 60)
