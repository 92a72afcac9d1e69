# conventional-front.yaml: the trade-off of the conventional petal (designs/conventional.yaml)
# between how far downrange it separates and how far it has pitched by then: a tall scoop
# (radius) on a light petal separates soonest but has turned furthest when it lets go (a petal
# that pitches more before it clears sweeps closer to the fins), a low scoop on a heavy petal
# separates later but flatter. The variables, terms and constraints are those of
# conventional-balanced.yaml; the pareto section names the front's two metrics
# (docs/optimizer.md, "Reading a front").
#
#   sabot pareto objectives/conventional-front.yaml --out results/pareto/conventional-front
#
# Used by default-campaign.yaml (study conventional-front).

name: conventional-front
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

# The front: min separation_distance_m with max_theta_to_separation_deg <= eps over `points`
# bounds between the two single-metric ends; the scales are what the phases divide each metric
# by (a 1 m change of separation, a 1 deg change of pitch). No reference point: the hypervolume
# is taken against the front's nadir + 10 % of each range (summary.json says which).
pareto:
  metrics: [separation_distance_m, max_theta_to_separation_deg]
  scales: [1.0, 1.0]
  points: 5
