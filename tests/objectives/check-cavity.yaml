# check-cavity.yaml: the check problem of the default optimisation strategy (tests/cli_check.sh),
# on purpose not one of the shipped objectives: the cavity of the petal with holes
# (designs/lift-hole.yaml) - its start, length and depth - for an early separation with little
# pitching before it, at a fixed petal mass. The landscape has several basins (a dense grid
# finds near-equal minima at different cavities) and a geometric constraint (the cavity must
# end on the petal: start + length <= 45 mm) that cuts the box.
#
#   sabot optimize tests/objectives/check-cavity.yaml
#
# The method section names no strategy: the default one (sample-polish: a space-filling sample,
# then local polishes from its best points) is what is checked.

name: check-cavity
base_design: ../../designs/lift-hole.yaml
fixed:
  run.until_downrange_m: 4         # every separation of the box happens before 2 m
  mass.petal_mass_kg: 0.0136       # the base design's own mass, fixed

variables:
  geometry.cavity.start_mm: {lower: 22.2, upper: 34.0, initial: 28.0}   # behind the scoop's foot
  geometry.cavity.length_mm: {lower: 4.0, upper: 18.0, initial: 8.0}
  geometry.cavity.amplitude_mm: {lower: 0.5, upper: 7.5, initial: 3.0}  # the wall is 8.5 mm

objective:
  separation_distance_m: {weight: 1.0, scale: 1.0, if_not_reached: 6.0}
  max_theta_to_separation_deg: {weight: 0.1, scale: 1.0}   # 10 deg of pitch count as 1 m

penalties: {infeasible: 100.0, kernel_failure: 100.0}

method: {seed: 1}                  # the default strategy and its default budget
