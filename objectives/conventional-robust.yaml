# conventional-robust.yaml: the conventional petal (designs/conventional.yaml) made robust to the
# way it leaves the dart. Each design is flown twice, rotating about its CG (mode cg: the dart
# does not push back) and with the penalty contact (mode contact: the dart pushes back), and
# the worse of the two objectives counts. Two response constraints bound what the petal does
# while it can still touch the dart: its pitch before separation, in both modes, and the peak
# contact force (mode contact). Used by default-campaign.yaml.
#
#   sabot optimize objectives/conventional-robust.yaml
#
# Metrics are recorded per mode as METRIC@cg and METRIC@contact, and so are the margins of the
# response constraints (margin_max_theta_to_separation_deg_max@cg, ...). See balanced.yaml for
# every section explained at length.

name: conventional-robust
base_design: ../designs/conventional.yaml

evaluate:
  modes: [cg, contact]             # one kernel run per mode and point
  combine: worst                   # the larger of the two objectives

variables:                         # as conventional-balanced.yaml
  geometry.scoop.radius_mm: {lower: 6.0, upper: 11.0, initial: 9.0}
  geometry.scoop.angle_deg: {lower: 20.0, upper: 60.0, initial: 35.0}
  mass.petal_mass_kg: {lower: 0.012, upper: 0.020, initial: 0.0179}

objective:                         # in each mode; then the worst of the two
  contact_time_s: {weight: 1.0, scale: 1.0e-3}
  separation_distance_m: {weight: 1.0, scale: 1.0, if_not_reached: 8.0}

response_constraints:              # met in every mode
  max_theta_to_separation_deg: {max: 4.0}    # at most 4 deg of pitch before separation
  peak_contact_force_N: {max: 15.0}          # mode contact (0 in mode cg); 11 - 95 N in the box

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
