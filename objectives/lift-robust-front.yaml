# lift-robust-front.yaml: the robust front of the lift petal (designs/lift.yaml): how hard its
# discard pushes the dart sideways on average (the mean lateral impulse over the draws of
# discard-uncertainty.yaml, common random numbers) against how far downrange it separates. A
# petal that lifts off early leaves the dart sooner but may kick it harder; the front says what
# each millimetre-second of lateral impulse costs in separation distance (docs/optimizer.md,
# "Reading a front"). Each evaluation runs the nominal trajectory and `samples` discards.
#
#   sabot pareto objectives/lift-robust-front.yaml --out results/pareto/lift-robust-front
#
# Used by robust-front-campaign.yaml. dart_impulse_Ns.mean is the robust section's statistic
# recorded as a metric (docs/optimizer.md, "Metrics").

name: lift-robust-front
base_design: ../designs/lift.yaml

variables:
  geometry.scoop.position_mm: {lower: 4.0, upper: 20.0, initial: 12.0}
  geometry.scoop.angle_deg: {lower: 20.0, upper: 60.0, initial: 35.0}

objective:                         # recorded; the front minimises its own metrics
  separation_distance_m: {weight: 1.0, scale: 1.0, if_not_reached: 8.0}

robust:
  uncertainty: discard-uncertainty.yaml
  samples: 8
  metric: dart_impulse_Ns
  statistic: mean
  weight: 1.0
  scale: 1.0e-3                    # 1 mN s of lateral impulse

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

constraints:
  petals_per_sabot: 3

response_constraints:
  min_clearance_after_separation_m: {min: 0.003, scale: 0.001, if_not_reached: 0.0}

method:
  strategy: sample-polish
  sample_points: 16
  polish: 1
  algorithm: LN_NELDERMEAD
  maxeval: 12
  refine_algorithm: LN_COBYLA
  refine_maxeval: 6
  initial_step: 0.1
  seed: 1

# the front: min mean lateral impulse with separation distance <= eps over 3 bounds
pareto:
  metrics: [dart_impulse_Ns.mean, separation_distance_m]
  scales: [1.0e-3, 1.0]
  points: 3
