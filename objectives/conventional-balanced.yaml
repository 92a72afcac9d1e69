# conventional-balanced.yaml: the balanced objective (see balanced.yaml) on the conventional
# petal (designs/conventional.yaml: blunt leading edge, scoop at the leading edge, no cavity).
# Its scoop stays at the leading edge (position 0): the variables are the scoop's radius and
# angle and the petal mass. A cavity could be added by naming geometry.cavity.amplitude_mm.
# Used by default-campaign.yaml.

name: conventional-balanced
base_design: ../designs/conventional.yaml

variables:
  geometry.scoop.radius_mm:        # r_s, top of the scoop: r_p = 4 < r_s < R_b = 12.5
    lower: 6.0
    upper: 11.0
    initial: 9.0
  geometry.scoop.angle_deg:        # delta_s, scoop cone inclination to the axis
    lower: 20.0
    upper: 60.0
    initial: 35.0
  mass.petal_mass_kg:              # conventional.yaml's own mass is 17.9 g
    lower: 0.012
    upper: 0.020
    initial: 0.0179

objective:
  contact_time_s: {weight: 1.0, scale: 1.0e-3}
  separation_distance_m: {weight: 1.0, scale: 1.0, if_not_reached: 8.0}

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

constraints:
  petal_mass_min_kg: 0.013
  petal_mass_max_kg: 0.019
  sabot_mass_max_kg: 0.054
  petals_per_sabot: 3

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
