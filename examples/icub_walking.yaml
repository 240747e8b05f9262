# Whole-body walking of iCub (Dafarra et al.), with the authors' settings from
# ../shared/design/reference-settings.md. The URDF is not part of this
# repository: robot.urdf points at it by path (relative to this file);
# --set robot.urdf=PATH points at another copy.
description: iCub walking, 2 s horizon, 0.1 s step
horizon: {intervals: 20, dt: 0.1}

robot:
  plugin: urdf_robot
  urdf: ../../shared/robots/iCubGazeboV2_5/model.urdf
  base_link: root_link
  joints: [torso_pitch, torso_roll, torso_yaw,
           l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow,
           r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow,
           l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll,
           r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
  angle_unit: deg
  initial_posture: {torso_pitch: 15, torso_roll: 0, torso_yaw: 0,
                    l_shoulder_pitch: -7, l_shoulder_roll: 22, l_shoulder_yaw: 11, l_elbow: 30,
                    r_shoulder_pitch: -7, r_shoulder_roll: 22, r_shoulder_yaw: 11, r_elbow: 30,
                    l_hip_pitch: 5.082, l_hip_roll: 0.406, l_hip_yaw: -0.131, l_knee: -45.249,
                    l_ankle_pitch: -26.454, l_ankle_roll: -0.351,
                    r_hip_pitch: 5.082, r_hip_roll: 0.406, r_hip_yaw: -0.131, r_knee: -45.249,
                    r_ankle_pitch: -26.454, r_ankle_roll: -0.351}
  # With a level root link this posture pitches both soles by 13.7 degrees;
  # tilt the base so that the soles are level (the root's axes are not assumed).
  base_orientation: level_soles
  feet:
    left: {frame: l_sole, rectangle: {x: [0.1265, -0.0635], y: [0.041, -0.049], z: -0.01}}
    right: {frame: r_sole, rectangle: {x: [0.1265, -0.0635], y: [0.041, -0.049], z: -0.01}}
  # The paper starts from the robot translated to the target; with our exact
  # Hessian that guess ended in restoration failure (docs/walking.md), the
  # standing guess plans a step.
  guess_translation: [0, 0, 0]

dynamics:
  - {plugin: floating_base, position_limits: {l_shoulder_roll: [10, 160], r_shoulder_roll: [10, 160]}}
  # planar_gate_floor: with tanh(k_t h) = 0 in stance, the 8 planar rows of a flat
  # foot's 4 points act on its 3 planar degrees of freedom and their multipliers
  # diverge in warm starts (1e18 measured); 1e-3 keeps them independent and made
  # warm-started iterations 10-50x faster (docs/walking.md).
  # M_V planar 0.75 m/s (reference: 2): a loaded foot hovering 0.5-0.9 mm up crept
  # 1.1-1.2 mm per knot at (tanh(k_t h) + eps) M_V (0.94 mm with 1 m/s).
  - {plugin: contact_points, friction: 0.3, k_h: 300, k_t: 10, K_f: 200,
     M_f: [100, 100, 100], M_V: [0.75, 0.75, 5], planar_gate_floor: 1.0e-3}
  - {plugin: centroidal_momentum}

constraints:
  - {plugin: com_consistency}
  - {plugin: momentum_consistency}
  - {plugin: contact_kinematics}
  - {plugin: unit_quaternion}
  - {plugin: feet_lateral_distance, min_distance: 0.10}
  - {plugin: com_height_bound, fraction: 0.5}
  # A stance the legs reach: without it the same foot stepped again and again
  # (lynx: 35 cm, then 70 cm). The CoM must get over the front foot before the
  # rear one lifts, so at 5 cm/s a short stance is what makes steps frequent:
  # 0.25 m gave 2 steps in 10 s on iCub, 0.14 m 3 and 0.11 m 4 (docs/walking.md).
  - {plugin: feet_sagittal_distance, max_distance: 0.11}

bounds:
  momentum: {lower: [-.inf, -.inf, -.inf, -10, -10, -10], upper: [.inf, .inf, .inf, 10, 10, 10]}

costs:
  # A heavier centroid task with gentler growth than the reference (100 x 10,
  # growth (30, 30, 1)) makes the step the better optimum (as on lynx).
  - {plugin: contact_centroid, name: centroid, weight: 20000, reference_offset: [0.1, 0, 0],
     growth: [3, 3, 1]}
  - {plugin: com_velocity, name: com_velocity, desired_velocity: [0.05, 0, 0], weights: [10, 0.1, 1]}
  - {plugin: frame_orientation, name: torso_orientation, frame: neck_2}
  - {plugin: force_regularization, name: force_regularization}
  - {plugin: joint_regularization, name: joint_regularization}
  - {plugin: swing_height, name: swing_height, height: 0.02}
  - {plugin: foot_yaw, name: foot_yaw}
  - {plugin: point_velocity_control, name: point_velocity_control, weights: [1, 1, 5]}
  - {plugin: base_angular_velocity, name: base_angular_velocity}
  # With the trapezoidal rule a control enters each defect as u_k + u_k+1: the
  # base linear velocity, the quaternion rate and the force rates are otherwise
  # free to alternate +a, -a between knots. Small penalties pick the smooth plan.
  - {plugin: quadratic, name: base_velocity, variable: base_v, weights: [1, 1, 1]}
  - {plugin: quadratic, name: base_quaternion_rate, variable: base_qdot, weights: [1, 1, 1, 1]}
  - {plugin: force_rate_control, name: force_rate_control}

integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver:
  plugin: ipopt
  # Each solver's settings in its own block: --set solver.plugin=riccati_ipm
  # switches to the structure-exploiting solver (docs/riccati-ipm.md).
  ipopt:
    options: {tol: 1.0e-4, constr_viol_tol: 1.0e-4, dual_inf_tol: 1.0, compl_inf_tol: 1.0e-3,
              # The first plan is taken at its first iterate within acceptable_tol
              # 0.1 (scaled NLP error) and the constraint tolerance 1e-4; the warm
              # plans at 1e-2 (below). 150 -> 126 iterations (objective
              # 1,544.20 -> 1,544.82), 12-16% less time, still
              # four alternating steps in 10 s (docs/walking.md). With 1 instead of
              # 0.1 lynx stopped at the standing plan.
              acceptable_tol: 0.1, acceptable_constr_viol_tol: 1.0e-4, acceptable_iter: 1,
              max_iter: 3000, nlp_scaling_max_gradient: 100, mu_strategy: adaptive,
              # MUMPS's automatic scaling, recomputed at every factorisation, doubled
              # the time per iteration. SCOTCH orders the KKT matrix for a 3-4x
              # faster factorisation than the automatic choice (AMF); the plugin's
              # ordering_threads: 1 keeps it reproducible.
              mumps_scaling: 0, mumps_pivot_order: 3,
              # The first horizon needs Hessian perturbations up to 1e11 for a while;
              # Ipopt shrinks them by perturb_dec_fact per iteration, and 0.1 instead
              # of 1/3 shortens the tail of tiny steps (iCub: 399 -> 374 iterations;
              # lynx: 492 -> 271). Warm starts keep 1/3 (below).
              perturb_dec_fact: 0.1,
              # The first horizon, 2026-12-17: MUMPS without its maximum-transversal
              # permutation (KKT factors 30% smaller, every solve), the carried
              # perturbation (carry_regularization, below), a scaled-up objective and
              # the multiplier step that minimises the dual infeasibility. The first
              # two alone took 986-1,056 iterations; the last two alone 167-188 at
              # 0.14 s each, and iCub's walk from that plan failed.
              # iCub, with carry_regularization_decrease 0.1: 374 -> 150 iterations,
              # 54 -> 8.6-9.6 s (docs/walking.md). The warm starts reset the last two.
              mumps_permuting_scaling: 0, obj_scaling_factor: 10,
              alpha_for_y: min-dual-infeas}
    # Receding-horizon iterations: the first acceptable iterate ends a solve
    # (with two in a row, as lynx has, iCub failed 14 solves in 10 s instead of
    # 7), and a solve is bounded; the driver then runs the fallback plan and
    # resumes the search from the stopped iterate (mpc.resume_unconverged). A
    # barrier floor keeps warm starts off their bounds (the adaptive barrier
    # otherwise drops to the start's tiny complementarity and takes short
    # steps), and the carried Hessian perturbation spares Ipopt's unperturbed
    # trial factorisation. 10 s walk, median MPC iteration: 5.03 s without both,
    # 2.45 s with a floor of 1e-5, 1.92 s with 1e-4, 1.39 s with 1e-3, and 1.20 s
    # with the carried perturbation too (18 warm-start Ipopt iterations at 0.068
    # s; with the floor at 1e-5 the carried perturbation had left the fourth
    # step in the air at 10 s) (docs/walking.md).
    # mumps_permuting_scaling 0 (above) makes a warm Ipopt iteration 0.045 s
    # instead of 0.068 s. A bound of 100 Ipopt iterations (was 150) keeps every
    # warm-started iteration under 5 s for 10 of 99 solves failed instead of 6-8
    # (10 s walks, docs/walking.md).
    warm_start_options: {acceptable_tol: 1.0e-2, acceptable_iter: 1, max_iter: 100,
                         mu_min: 1.0e-3,
                         perturb_dec_fact: 0.333333, obj_scaling_factor: 1, alpha_for_y: primal}
    # No wall-clock deadline: the budget is max_iter, so the walk is the same on
    # any host (the deadline of 9 s acted on slow hosts only; benchmarks/RESULTS.md).
    carry_regularization: always
    # 0.1 instead of 1/3 for the first horizon (362 -> 150 iterations); the warm
    # starts use it too (the 10 s walk in docs/walking.md is measured with it).
    carry_regularization_decrease: 0.1
  riccati_ipm:
    # The first horizon as Ipopt solves it: the adaptive barrier, a scaled-up
    # objective, the multiplier step that minimises the dual infeasibility,
    # and the first iterate within acceptable_tol 0.1 ends the solve. The hard
    # path equalities (kinematics) nearly exact in the factorisation: with
    # 1e-8 iCub's first horizon stalled at 1,400 (docs/riccati-ipm.md).
    equality_regularization: 1.0e-10
    mu_strategy: adaptive
    obj_scaling_factor: 10
    alpha_for_y: min_dual_infeasibility
    perturbation_decrease: 0.1
    tol: 1.0e-4
    constr_viol_tol: 1.0e-4
    dual_inf_tol: 1.0
    compl_inf_tol: 1.0e-3
    acceptable_tol: 0.1
    acceptable_constr_viol_tol: 1.0e-4
    acceptable_iter: 1
    max_iterations: 1000

# Receding horizon: each iteration applies the first 0.1 s and warm-starts the
# next. The step state machine moves the centroid reference 10 cm each time the
# plan's centroid reaches it 30% of the horizon ahead (the authors' rule: the
# next step is planned while the current one is in the air; moving it at each
# executed touch-down made the same foot step again and again), and reports the
# executed steps in summary.json. Spreading each move over 0.5 s (5 iterations)
# instead of one jump: 10-20% fewer warm-start iterations and failed solves.
# Five failed solves in a row: the fifth runs the last feasible iterate of
# its search instead of the fallback plan (which lasts 20). On this machine's
# rounding no chain is that long; with OpenBLAS's Sandybridge kernels iCub's
# resumed searches failed 20 times in a row and the run stopped at 7.7 s
# (docs/walking.md). With 3, lynx took another, dearer path here.
mpc: {duration: 10.0, resume_unconverged: true, feasible_iterate_after_failures: 5}
hooks:
  - {plugin: walking_steps, advance: 0.1, advance_on: planned_centroid, advance_time: 0.5}
