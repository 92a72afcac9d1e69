# lift-balanced.yaml: the balanced objective (see balanced.yaml) on the lift-separation petal
# without holes (designs/lift.yaml): scoop position, scoop angle and petal mass. Used by
# default-campaign.yaml.

name: lift-balanced
base_design: ../designs/lift.yaml

variables:
  geometry.scoop.position_mm: {lower: 4.0, upper: 20.0, initial: 12.0}
  geometry.scoop.angle_deg: {lower: 20.0, upper: 60.0, initial: 35.0}
  mass.petal_mass_kg: {lower: 0.010, upper: 0.018, initial: 0.0141}

objective:
  contact_time_s: {weight: 1.0, scale: 1.0e-3}
  separation_distance_m: {weight: 1.0, scale: 1.0, if_not_reached: 8.0}

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

constraints:
  petal_mass_min_kg: 0.011
  petal_mass_max_kg: 0.017
  sabot_mass_max_kg: 0.048
  petals_per_sabot: 3

# The petal must stay away once it has separated (docs/model.md section 7): the closest
# re-approach of its lowest point to the dart after separation, to the end of the run, at
# least 3 mm. A petal that lifts off and then falls back to within a few mm of the dart (the
# prototype's lift optimum came back to 1.1 mm at 4.8-6 m) is a re-contact or fin-strike hazard,
# not a separation; 3 mm is three separation clearances. A run with no separation counts as 0
# (if_not_reached): infeasible.
response_constraints:
  min_clearance_after_separation_m: {min: 0.003, scale: 0.001, if_not_reached: 0.0}

method:                            # sample-polish, as balanced.yaml explains
  strategy: sample-polish
  sample_points: 60
  polish: 4
  algorithm: LN_NELDERMEAD
  maxeval: 80
  refine_algorithm: LN_COBYLA
  refine_maxeval: 40
  xtol_rel: 1.0e-6
  initial_step: 0.1
  seed: 1

pareto:
  points: 3
