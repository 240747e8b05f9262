# The Goddard rocket (COPS 3.0 benchmark, normalised data): maximise the final
# altitude with free final time. Known optimum: final altitude 1.0128.
description: Goddard rocket, COPS normalised data
horizon: {intervals: 200, final_time_variable: final_time}
variables:
  - {name: final_time, kind: parameter, lower: [0.05], upper: [1.0], initial_guess: [0.2]}
dynamics:
  - plugin: goddard_rocket
constraints:
  - {plugin: fix_value, name: burn_out, variable: mass, value: [0.6], knots: final}
costs:
  # Maximise h(T): minimise -h at the final knot.
  - {plugin: linear, name: altitude, variable: altitude, coefficients: [-1], type: mayer}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver:
  plugin: ipopt
  options: {tol: 1.0e-9, max_iter: 2000}
