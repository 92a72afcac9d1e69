# lift-hole-strength.yaml: tune the lift-separation petal with pressurising holes
# (designs/lift-hole.yaml) for a short interaction and an early separation, with the petal's
# strength under launch loads as the constraint in place of a per-petal mass floor.
#
#   sabot optimize objectives/lift-hole-strength.yaml --out results/optimize/lift-hole-strength
#
# The objectives balanced.yaml and lift-balanced.yaml bound the mass from below
# (petal_mass_min_kg), a floor that stands for the strength the trajectory model does not
# compute, and set it directly (mass.petal_mass_kg, a uniform density scale that leaves the
# geometry, and so the stresses, almost unchanged): their optima sit on the floor. Here the
# launch-load check of the design's launch section (docs/model.md s14: 350 MPa base pressure,
# the discard's default dart, 7075-T6, SF 1, engagement 0.5, stated assumptions) bounds the
# design instead: strength_margin >= 0 (the groove shear and the axial wall stress both within
# yield). The mass is not a variable: it follows the geometry the optimiser moves (the scoop's
# position and cone angle, the cavity's start, length and depth). docs/optimizer.md explains
# what the optimum trades.

name: lift-hole-strength

base_design: ../designs/lift-hole.yaml

variables:
  geometry.scoop.position_mm:      # xi_ls: aft lifts the petal nearer its CG, shortens the
    lower: 0.0                     #   grooves (the inner face starts at the scoop's foot)
    upper: 12.2
    initial: 12.0
  geometry.scoop.angle_deg:        # delta_s: a steeper cone ends its foot sooner, which
    lower: 25.0                    #   lengthens the grooves behind it
    upper: 75.0
    initial: 35.0
  geometry.cavity.start_mm:        # xi_c: on the inner face, behind the scoop's foot
    lower: 10.0
    upper: 36.0
    initial: 22.2
  geometry.cavity.length_mm:       # l: no groove contact under the cavity
    lower: 2.0
    upper: 14.0
    initial: 8.0
  geometry.cavity.amplitude_mm:    # h: a deeper cavity is lighter and thins the wall
    lower: 0.5
    upper: 6.0
    initial: 3.0

objective:
  contact_time_s:
    weight: 1.0
    scale: 1.0e-3                  # 1 ms of contact
  separation_distance_m:
    weight: 1.0
    scale: 1.0                     # 1 m downrange
    if_not_reached: 8.0            # worse than any reached value (run.until_downrange_m = 6 m)

penalties:
  infeasible: 100.0
  kernel_failure: 100.0

# No mass floor: the strength constraint below takes its place. The geometric margins (the
# cavity on the inner face and in the wall, the scoop on the petal, the ring's chamfer ahead
# of the scoop) are always checked; the wall above the cavity is kept at 1 mm as in
# balanced.yaml, and the sabot's mass bounded from above only.
constraints:
  petal_mass_max_kg: 0.018
  sabot_mass_max_kg: 0.054
  petals_per_sabot: 3
  min_wall_mm: 1.0
  tolerance: 1.0e-6

response_constraints:
  # launch loads: the weaker of the groove shear and the wall stress margins (>= 0 holds;
  # 0.05 of margin is a change that matters)
  strength_margin: {min: 0.0, scale: 0.05}
  # the petal stays away once separated (balanced.yaml): at least 3 mm to the end of the run
  min_clearance_after_separation_m: {min: 0.003, scale: 0.001, if_not_reached: 0.0}

method:
  strategy: sample-polish
  sample_points: 100               # 20 per variable
  polish: 4
  algorithm: LN_NELDERMEAD
  maxeval: 80
  refine_algorithm: LN_COBYLA
  refine_maxeval: 40
  xtol_rel: 1.0e-6
  initial_step: 0.1
  seed: 1
  sensitivity_step: 0.01
