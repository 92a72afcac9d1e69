# min-contact.yaml: tune the lift-separation petal with pressurising holes
# (designs/lift-hole.yaml) for the shortest contact
# with the projectile (contact time: the time any point of the petal's inner side is below the
# projectile surface), under mass limits. Separation distance is listed with weight 0: it does
# not count in the objective, but it is recorded and `sabot pareto` uses its scale.
#
#   sabot optimize objectives/min-contact.yaml
#
# Units are in the key names. See balanced.yaml for every section explained at length.

name: min-contact
base_design: ../designs/lift-hole.yaml  # relative to this file's folder

variables:                         # any numeric design key: {lower, upper, initial}
  geometry.scoop.position_mm:      # xi_ls, axial position of the primary lifting surface
    lower: 4.0                     #   the ring chamfer (3.2 mm long) must fit ahead of it
    upper: 12.2                    #   the cavity (start 22.2 mm) must stay behind the scoop's
    initial: 12.0                  #   foot xi_ls + 10.0 mm (a geometric margin, checked)
  geometry.cavity.amplitude_mm:    # h, depth of the pressurised cavity in the inner face
    lower: 0.5
    upper: 6.0                     #   the wall is R_b - r_p = 8.5 mm thick
    initial: 3.0
  mass.petal_mass_kg:              # fixes the petal mass; lift-hole.yaml's own is 13.6 g
    lower: 0.010
    upper: 0.018
    initial: 0.0136

objective:                         # minimised: sum of weight * value / scale
  contact_time_s: {weight: 1.0, scale: 1.0e-3}                         # 1 ms
  separation_distance_m: {weight: 0.0, scale: 1.0, if_not_reached: 8.0} # m when not reached by
                                                                        # the run's 6 m
penalties:
  infeasible: 100.0                # a geometric margin < 0: the kernel is not run
  kernel_failure: 100.0            # the kernel failed (reason recorded in history.csv)

constraints:                       # continuous margins, >= 0 satisfied
  petal_mass_min_kg: 0.011
  petal_mass_max_kg: 0.017
  sabot_mass_max_kg: 0.048         # 3 petals
  petals_per_sabot: 3
  min_wall_mm: 1.0                 # wall left above a cavity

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
