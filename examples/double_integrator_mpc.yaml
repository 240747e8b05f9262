# Receding-horizon regulation of a double integrator to position 1: each MPC
# iteration solves a 1 s horizon, applies the first interval and warm-starts
# the next from the shifted primal-dual solution.
description: receding-horizon double integrator
horizon: {intervals: 20, dt: 0.05}
dynamics:
  - {plugin: double_integrator, acceleration_bound: 5}
initial_state: {position: [0], velocity: [0]}
costs:
  - {plugin: quadratic, name: tracking, variable: position, weights: [100], reference: [1]}
  - {plugin: quadratic, name: damping, variable: velocity, weights: [1]}
  - {plugin: quadratic, name: effort, variable: acceleration, weights: [0.1]}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver:
  plugin: ipopt
  options: {tol: 1.0e-8}
mpc: {duration: 2.0, apply_intervals: 1}
