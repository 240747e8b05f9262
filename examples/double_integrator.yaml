# Minimum-energy transfer of a double integrator: x'' = u from rest at 0 to rest
# at 1 in 1 s, minimising the integral of u^2. Known optimum: 12, u(t) = 6 - 12 t.
description: double-integrator minimum-energy transfer
horizon: {intervals: 100, final_time: 1.0}
dynamics:
  - plugin: double_integrator
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: fix_value, name: final_position, variable: position, value: [1], knots: final}
  - {plugin: fix_value, name: final_velocity, variable: velocity, value: [0], knots: final}
costs:
  # quadratic is sum w (v - r)^2 / 2, so w = 2 gives u^2.
  - {plugin: quadratic, name: effort, variable: acceleration, weights: [2]}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver:
  plugin: ipopt
  options: {tol: 1.0e-10}
