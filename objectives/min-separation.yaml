# min-separation.yaml: tune the lift-separation petal with pressurising holes
# (designs/lift-hole.yaml) for the shortest separation distance: the downrange distance at which
# the lowest point of the petal clears the projectile surface by the separation clearance
# (1 mm) for good. Contact time is listed with weight 0 (recorded, used by `sabot pareto`).
#
#   sabot optimize objectives/min-separation.yaml
#
# Units are in the key names. See balanced.yaml for every section explained at length.

name: min-separation
base_design: ../designs/lift-hole.yaml  # relative to this file's folder

variables:                         # any numeric design key: {lower, upper, initial}
  geometry.scoop.position_mm:      # xi_ls, axial position of the primary lifting surface
    lower: 4.0                     #   the ring chamfer (3.2 mm long) must fit ahead of it
    upper: 20.0
    initial: 12.0
  geometry.cavity.start_mm:        # xi_c: the cavity must start behind the scoop's foot
    lower: 14.0                    #   (xi_ls + 10.0 mm): a geometric margin, checked
    upper: 30.0
    initial: 22.2
  geometry.cavity.amplitude_mm:    # h, depth of the pressurised cavity
    lower: 0.5
    upper: 6.0
    initial: 3.0
  mass.petal_mass_kg:              # fixes the petal mass; lift-hole.yaml's own is 13.6 g
    lower: 0.010
    upper: 0.018
    initial: 0.0136

objective:                         # minimised: sum of weight * value / scale
  separation_distance_m:
    weight: 1.0
    scale: 1.0                     # 1 m downrange
    if_not_reached: 8.0            # m counted when not reached within the run (6 m)
  contact_time_s: {weight: 0.0, scale: 1.0e-3}

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

constraints:
  petal_mass_min_kg: 0.011
  petal_mass_max_kg: 0.017
  sabot_mass_max_kg: 0.048
  petals_per_sabot: 3
  min_wall_mm: 1.0

method:                            # sample-polish, as balanced.yaml explains
  strategy: sample-polish
  sample_points: 80               # 4 variables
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
