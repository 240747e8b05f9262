# The riccati_ipm solver: an interior-point method with a stage-wise Riccati
# recursion. Its numerics are a static library so the tests can reach the KKT
# solver directly; the plugin module wraps it.
find_package(TBB QUIET CONFIG)
option(OCELOT_NATIVE_ARCH "Compile the riccati_ipm numerics for this machine's CPU (-march=native)" ON)
add_library(ocelot_riccati_numerics STATIC stage_layout.cpp riccati_kkt.cpp interior_point.cpp)
target_link_libraries(ocelot_riccati_numerics PUBLIC ocelot_core Eigen3::Eigen)
target_include_directories(ocelot_riccati_numerics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(ocelot_riccati_numerics PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                         CXX_VISIBILITY_PRESET hidden)
if(OCELOT_NATIVE_ARCH)
  # Vector width changes Eigen's static alignment, which the ABI tag records:
  # keep it at the core's 16 bytes (no fixed-size Eigen object crosses the
  # plugin boundary; the wide kernels still run on the heap matrices).
  target_compile_options(ocelot_riccati_numerics PUBLIC -march=native)
  target_compile_definitions(ocelot_riccati_numerics PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  # GCC 12 warns inside its own avx512fintrin.h when Eigen inlines the AVX-512
  # kernels (GCC bug 105593, fixed in GCC 13); the warning is in the compiler's header.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(ocelot_riccati_numerics PUBLIC -Wno-maybe-uninitialized)
  endif()
endif()
ocelot_add_plugin(riccati_ipm SOURCES plugin.cpp LIBRARIES ocelot_riccati_numerics)
target_include_directories(ocelot_riccati_ipm PRIVATE ${PROJECT_SOURCE_DIR}/solvers)
