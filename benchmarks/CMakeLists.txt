# Benchmarks. Each block is guarded so that the others still configure without it; append
# new targets below.

get_filename_component(OCELOT_BENCH_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

# --- ocelot_robot: per-knot kinematics of the walking planner on iCub ---------------------
find_package(benchmark QUIET)
if(benchmark_FOUND AND TARGET ocelot_robot)
  add_executable(bench_robot_kinematics robot_kinematics.cpp)
  target_link_libraries(bench_robot_kinematics PRIVATE ocelot_robot benchmark::benchmark)
  target_compile_definitions(bench_robot_kinematics PRIVATE
    OCELOT_SOURCE_DIR="${OCELOT_BENCH_SOURCE_ROOT}")
endif()

# --- NLP evaluation and Ipopt iteration cost at walking size ------------------------------
if(TARGET ocelot_core)
  add_executable(bench_nlp_walking_size nlp_walking_size.cpp)
  target_link_libraries(bench_nlp_walking_size PRIVATE ocelot_core)
  add_dependencies(bench_nlp_walking_size ocelot_examples ocelot_trapezoidal ocelot_multiple_shooting ocelot_ipopt)
endif()

# --- receding-horizon walk: wall time per MPC iteration and its split ---------------------
if(TARGET ocelot_core)
  add_executable(bench_mpc_walking mpc_walking.cpp)
  target_link_libraries(bench_mpc_walking PRIVATE ocelot_core)
  target_compile_definitions(bench_mpc_walking PRIVATE OCELOT_SOURCE_DIR="${OCELOT_BENCH_SOURCE_ROOT}")
endif()

# --- MUMPS call counter (LD_PRELOAD): factorisations per Ipopt iteration ------------------
find_path(OCELOT_DMUMPS_C_INCLUDE dmumps_c.h)
if(OCELOT_DMUMPS_C_INCLUDE)
  add_library(ocelot_mumps_counter MODULE mumps_counter.cpp)
  target_include_directories(ocelot_mumps_counter PRIVATE ${OCELOT_DMUMPS_C_INCLUDE})
  target_link_libraries(ocelot_mumps_counter PRIVATE ${CMAKE_DL_LIBS})
  set_target_properties(ocelot_mumps_counter PROPERTIES
    PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
  if(TARGET ocelot_cli AND TARGET ocelot_ipopt)
    add_test(NAME MumpsCounter.CountsTheFactorisationsOfAnIpoptSolve
      COMMAND sh -c "LD_PRELOAD=$<TARGET_FILE:ocelot_mumps_counter> $<TARGET_FILE:ocelot_cli> run ${OCELOT_BENCH_SOURCE_ROOT}/examples/double_integrator.yaml --output ${CMAKE_CURRENT_BINARY_DIR}/mumps_counter_run 2>&1 | grep -E 'mumps_counter: [1-9][0-9]* factorisations'")
  endif()
endif()
