# balanced.yaml: tune the lift-separation petal with pressurising holes (designs/lift-hole.yaml)
# for a short interaction with the projectile AND an early separation, under mass limits.
#
#   sabot optimize objectives/balanced.yaml --out results/optimize/balanced
#
# Units are in the key names (mm, kg, s, m), exactly as in the design files. Every number here
# may be tuned; `sabot optimize` checks the file and names any mistake with its line.

name: balanced

# The design the optimiser starts from and modifies (path relative to this file's folder).
# The optimised design is written as best.yaml, a full design file `sabot run` takes as it is.
base_design: ../designs/lift-hole.yaml

# Design settings fixed before optimising: any key of a design file, numbers or words
# (run.mode: contact, model.gap_venting: none ...); none here.
# fixed:
#   run.until_downrange_m: 6
#
# Each point may be evaluated in several run modes or flight conditions, their objectives
# combined by their mean or the worst of them (metrics are then recorded as METRIC@CASE):
# evaluate:
#   modes: [cg, contact]
#   combine: worst

# The free variables: any numeric key of a design file, with its bounds and starting value
# (initial defaults to the base design's value). The optimiser works on each range scaled to
# [0, 1], so the bounds also set how far it looks.
variables:
  geometry.scoop.position_mm:      # xi_ls, axial position of the primary lifting surface
    lower: 4.0                     #   the 25 deg ring chamfer needs 1.5/tan(25 deg) = 3.2 mm
    upper: 12.2                    #   the cavity (start 22.2 mm) must stay behind the scoop's
    initial: 12.0                  #   foot xi_ls + 10.0 mm (r_s = 11, 35 deg)
  geometry.cavity.amplitude_mm:    # h, depth of the pressurised cavity in the inner face
    lower: 0.5
    upper: 6.0                     #   the wall is R_b - r_p = 8.5 mm thick
    initial: 3.0
  mass.petal_mass_kg:              # fixes the petal mass (density scaled, geometry unchanged)
    lower: 0.010
    upper: 0.018
    initial: 0.0136                #   the base design's own mass is 13.6 g

# The objective, minimised: sum over the terms of weight * value / scale. A scale is the size
# of a change that matters, in the metric's unit; the ratio of weights trades one term against
# the other. Metrics: contact_time_s, contact_distance_m, separation_distance_m,
# separation_time_s, max_theta_deg, final_downrange_m, axial_velocity_lost_mps,
# contact_impulse_Ns, peak_contact_force_N, mass_kg, Iyy_kg_m2, x_cg_m, r_cg_m.
objective:
  contact_time_s:
    weight: 1.0
    scale: 1.0e-3                  # 1 ms of contact
  separation_distance_m:
    weight: 1.0
    scale: 1.0                     # 1 m downrange
    if_not_reached: 8.0            # m counted when separation is not reached within the run
                                   # (run.until_downrange_m = 6 m): worse than any reached value

# Objective values recorded instead of running or trusting the kernel (stated, never silent).
penalties:
  infeasible: 100.0                # a geometric margin < 0: the kernel is not run
  kernel_failure: 100.0            # the kernel failed on this design (the reason is recorded)

# Constraints, as continuous margins (>= 0 satisfied). Geometric feasibility (cavity in the
# wall, cavity on the inner face, scoop on the petal, ring chamfer ahead of the scoop) is
# always checked; mass bounds are optional.
constraints:
  petal_mass_min_kg: 0.011
  petal_mass_max_kg: 0.017
  sabot_mass_max_kg: 0.048         # petals_per_sabot x petal mass
  petals_per_sabot: 3
  min_wall_mm: 1.0                 # wall left above the cavity
  tolerance: 1.0e-6                # on the scaled margins

# Bounds on any metric of the run (max, min; scale: the size of a margin that matters, default
# |bound|), as NLopt inequality constraints reported with their margins; others could be e.g.
#   max_theta_to_separation_deg: {max: 10}
#   min_contact_clearance_m: {min: -1.0e-4, scale: 1.0e-4}
# The petal must stay away once it has separated (docs/model.md section 7): the closest
# re-approach of its lowest point to the dart after separation, to the end of the run, at
# least 3 mm. A petal that lifts off and then falls back to within a few mm of the dart (the
# prototype's lift optimum came back to 1.1 mm at 4.8-6 m) is a re-contact or fin-strike hazard,
# not a separation; 3 mm is three separation clearances. A run with no separation counts as 0
# (if_not_reached): infeasible.
response_constraints:
  min_clearance_after_separation_m: {min: 0.003, scale: 0.001, if_not_reached: 0.0}

# The method. strategy sample-polish (the default): a global stage, sample_points points spread
# over the bounds (the initial point and a Latin hypercube), then local polishes by `algorithm`
# from the best `polish` distinct sample points, each followed by a short refining LN_COBYLA
# session that puts the answer on its active constraints. It is made for this landscape:
# contact time is 0 over much of the space and jumps, separation distance has kinks, so a
# single local search from one point stalls (docs/optimizer.md). algorithm: any
# derivative-free NLopt name; one that cannot take constraints runs inside AUGLAG
# automatically. maxeval counts kernel runs per polish (strategy starts: per start).
method:
  strategy: sample-polish
  sample_points: 60                # 20 per variable
  polish: 4                        # local searches from the 4 best distinct sample points
  algorithm: LN_NELDERMEAD         # robust on kinks; inside AUGLAG for the constraints
  maxeval: 80                      # per polish
  refine_algorithm: LN_COBYLA      # then up to refine_maxeval runs on the constraints
  refine_maxeval: 40
  xtol_rel: 1.0e-6
  initial_step: 0.1                # first steps: 10 % of each range
  seed: 1                          # the same seed gives the same history, row for row
  sensitivity_step: 0.01           # d(metric)/d(variable) at the optimum, step 1 % of the range

# `sabot pareto objectives/balanced.yaml`: number of separation-distance bounds.
pareto:
  points: 3
