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
if(TARGET ocelot_core AND TARGET ocelot_walking)
  add_executable(bench_mpc_walking mpc_walking.cpp)
  target_link_libraries(bench_mpc_walking PRIVATE ocelot_core ocelot_walking)
  target_compile_definitions(bench_mpc_walking PRIVATE OCELOT_SOURCE_DIR="${OCELOT_BENCH_SOURCE_ROOT}")
  # Runs repeated in fresh processes take the same path (a short, small lynx walk).
  add_test(NAME BenchMpcWalking.RepeatedRunsTakeTheSamePath
    COMMAND sh -c "out=$($<TARGET_FILE:bench_mpc_walking> --repeat 2 ${OCELOT_BENCH_SOURCE_ROOT}/robots/lynx/walking.yaml mpc.duration=0.3 horizon.intervals=4) && echo \"$out\" && echo \"$out\" | grep -q 'same path in all 2 runs .*: yes' && echo \"$out\" | grep -q 'the same steps .* in all: yes'")
  add_test(NAME BenchMpcWalking.ReportsTheStepsOfASummary
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/summary_steps.sh $<TARGET_FILE:bench_mpc_walking>)
  add_test(NAME BenchMpcWalking.RefusesABadRepeatCount
    COMMAND sh -c "out=$($<TARGET_FILE:bench_mpc_walking> --repeat 0 2>&1); test $? -eq 2 && echo \"$out\" | grep -q 'from 1 to 100'")
endif()

# --- the cold first walking horizon, each solver in turn: cost per iteration and ratio ----
if(TARGET ocelot_core AND TARGET ocelot_walking)
  add_executable(bench_first_horizon first_horizon.cpp)
  target_link_libraries(bench_first_horizon PRIVATE ocelot_core ocelot_walking)
  target_compile_definitions(bench_first_horizon PRIVATE OCELOT_SOURCE_DIR="${OCELOT_BENCH_SOURCE_ROOT}")
endif()

# --- MUMPS call counter (LD_PRELOAD): factorisations per Ipopt iteration ------------------
find_path(OCELOT_DMUMPS_C_INCLUDE dmumps_c.h)
if(OCELOT_DMUMPS_C_INCLUDE)
  add_library(ocelot_mumps_counter MODULE mumps_counter.cpp)
  target_include_directories(ocelot_mumps_counter PRIVATE ${OCELOT_DMUMPS_C_INCLUDE}
                                                          ${OCELOT_BENCH_SOURCE_ROOT}/solvers)
  target_link_libraries(ocelot_mumps_counter PRIVATE ${CMAKE_DL_LIBS})
  set_target_properties(ocelot_mumps_counter PROPERTIES
    PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
  if(TARGET ocelot_cli AND TARGET ocelot_ipopt)
    add_test(NAME MumpsCounter.CountsTheFactorisationsOfAnIpoptSolve
      COMMAND sh -c "LD_PRELOAD=$<TARGET_FILE:ocelot_mumps_counter> $<TARGET_FILE:ocelot_cli> run ${OCELOT_BENCH_SOURCE_ROOT}/examples/double_integrator.yaml --output ${CMAKE_CURRENT_BINARY_DIR}/mumps_counter_run 2>&1 | tee /dev/stderr | grep -E 'mumps_counter: [1-9][0-9]* factorisations'")
    # The elimination's flops, and a rate from them, both positive.
    add_test(NAME MumpsCounter.ReportsTheFlopsAndRateOfTheFactorisations
      COMMAND sh -c "LD_PRELOAD=$<TARGET_FILE:ocelot_mumps_counter> $<TARGET_FILE:ocelot_cli> run ${OCELOT_BENCH_SOURCE_ROOT}/examples/double_integrator.yaml --output ${CMAKE_CURRENT_BINARY_DIR}/mumps_counter_flops_run 2>&1 | tee /dev/stderr | awk '/Mflop per factorisation/ { if ($2 > 0 && $(NF-1) > 0) ok = 1 } END { exit !ok }'")
  endif()
  # One KKT matrix (written by the counter) under MUMPS's orderings.
  find_library(OCELOT_DMUMPS_SEQ_LIBRARY dmumps_seq)
  if(OCELOT_DMUMPS_SEQ_LIBRARY)
    add_executable(bench_mumps_orderings mumps_orderings.cpp)
    target_include_directories(bench_mumps_orderings PRIVATE ${OCELOT_DMUMPS_C_INCLUDE})
    target_link_libraries(bench_mumps_orderings PRIVATE ${OCELOT_DMUMPS_SEQ_LIBRARY})
    if(TARGET ocelot_cli AND TARGET ocelot_ipopt)
      set(kkt ${CMAKE_CURRENT_BINARY_DIR}/mumps_orderings_kkt.mtx)
      add_test(NAME MumpsOrderings.FactorisesADumpedKktMatrixUnderEachOrdering
        COMMAND sh -c "OCELOT_MUMPS_DUMP=${kkt} OCELOT_MUMPS_DUMP_AT=2 LD_PRELOAD=$<TARGET_FILE:ocelot_mumps_counter> $<TARGET_FILE:ocelot_cli> run ${OCELOT_BENCH_SOURCE_ROOT}/examples/double_integrator.yaml --output ${CMAKE_CURRENT_BINARY_DIR}/mumps_orderings_run > /dev/null 2>&1 && $<TARGET_FILE:bench_mumps_orderings> ${kkt} --orderings 3,0,6 --analyses 2 --factorisations 3 | tee /dev/stderr | grep -c -E '^(SCOTCH|AMD|QAMD) ' | grep -qx 6")
      add_test(NAME MumpsOrderings.RefusesAFileWithoutIpoptsControls
        COMMAND sh -c "printf '%%%%MatrixMarket matrix coordinate real symmetric\\n2 2 1\\n1 1 1.0\\n' > ${CMAKE_CURRENT_BINARY_DIR}/bare.mtx; $<TARGET_FILE:bench_mumps_orderings> ${CMAKE_CURRENT_BINARY_DIR}/bare.mtx 2>&1; test $? -eq 2")
    endif()
  endif()
endif()
