# lift-robust.yaml: a robust optimisation of the lift petal (designs/lift.yaml): the scoop's
# position and angle that minimise the mean + 2 sd of the dart's lateral impulse over the
# scatter of discard-uncertainty.yaml (each petal's own initial pitch rate and radial velocity,
# launch Mach), every candidate on the same 8 Sobol points (common random numbers:
# docs/robust.md). A small budget: it shows the method, it does not converge the answer.
#
#   sabot optimize objectives/lift-robust.yaml --out results/optimize/lift-robust
name: lift-robust
base_design: ../designs/lift.yaml

variables:
  geometry.scoop.position_mm: {lower: 4.0, upper: 20.0, initial: 12.0}
  geometry.scoop.angle_deg: {lower: 20.0, upper: 60.0, initial: 35.0}

# The nominal run's terms (weight 0: recorded, not optimised); the robust term below is the
# objective.
objective:
  contact_time_s: {weight: 0, scale: 1.0e-3}

# weight * statistic / scale is added to the terms' sum. statistic: mean, mean_plus_k_sigma
# (mean + k sd) or p95; metric: any output of a discard (dart_impulse_Ns, dart_peak_force_N,
# sabot_contact_time_s, petalK.METRIC, ...). The points are the file's sampling (method, seed),
# drawn once: each design point runs `samples` discards of its own design.
robust:
  uncertainty: discard-uncertainty.yaml
  samples: 8
  metric: dart_impulse_Ns
  statistic: mean_plus_k_sigma
  k: 2
  weight: 1.0
  scale: 1.0e-3                    # 1 mN s of lateral impulse

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

constraints:
  petals_per_sabot: 3

# The petal must stay away once it has separated (docs/model.md section 7): the closest
# re-approach of its lowest point to the dart after separation, to the end of the run, at
# least 3 mm. A petal that lifts off and then falls back to within a few mm of the dart (the
# prototype's lift optimum came back to 1.1 mm at 4.8-6 m) is a re-contact or fin-strike hazard,
# not a separation; 3 mm is three separation clearances. A run with no separation counts as 0
# (if_not_reached): infeasible.
response_constraints:
  min_clearance_after_separation_m: {min: 0.003, scale: 0.001, if_not_reached: 0.0}

method:
  strategy: sample-polish
  sample_points: 8
  polish: 1
  algorithm: LN_NELDERMEAD
  maxeval: 8
  refine_algorithm: LN_COBYLA
  refine_maxeval: 4
  initial_step: 0.1
  seed: 1
  sensitivity_step: 0.01
