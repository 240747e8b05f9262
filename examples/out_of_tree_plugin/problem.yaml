# Uses the out-of-tree plugin: a smooth L1 effort on the double integrator.
horizon: {intervals: 40, final_time: 1.0}
dynamics: [{plugin: double_integrator}]
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: fix_value, name: final_position, variable: position, value: [1]}
  - {plugin: fix_value, name: final_velocity, variable: velocity, value: [0]}
costs: [{plugin: smooth_effort, variable: acceleration, epsilon: 0.05}]
bounds:
  acceleration: {lower: [-10], upper: [10]}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
