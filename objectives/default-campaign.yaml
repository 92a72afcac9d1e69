# default-campaign.yaml: the project's main campaign. It optimises the three shipped designs
# (one optimisation study each, with the variables that make sense for each), the conventional
# petal again in two run modes with response constraints, the petal with holes again against its
# launch-load strength instead of a mass floor, sweeps the cavity of the petal with holes, and
# traces the conventional petal's front of separation distance against the pitch reached by
# separation (a real trade-off: contact time and separation distance are minimised together).
#
#   sabot campaign objectives/default-campaign.yaml --out results/campaign --force
#   sabot campaign objectives/default-campaign.yaml --out results/campaign --resume  # after a kill
#
# Paths are relative to this file's folder. Each study writes results/campaign/<name>/ and one
# row of results/campaign/campaign.csv. Studies and starts run side by side with --jobs N; the
# tables do not depend on N.

name: default

studies:
  # optimisations: an objective file each (sample-polish: a global sample, then polishes from
  # its best points; starts, sample_points, seed and maxeval may be overridden here)
  - name: conventional
    kind: optimize
    objective: conventional-balanced.yaml
  - name: lift
    kind: optimize
    objective: lift-balanced.yaml
  - name: lift-hole
    kind: optimize
    objective: balanced.yaml
  # the lift-hole petal with its strength under launch loads (strength_margin >= 0) in place of
  # the mass floor, the mass following the geometry (docs/optimizer.md)
  - name: lift-hole-strength
    kind: optimize
    objective: lift-hole-strength.yaml
  # the conventional petal flown in modes cg and contact (the worse counts), its pitch before
  # separation and its peak contact force bounded (response constraints)
  - name: conventional-robust
    kind: optimize
    objective: conventional-robust.yaml

  # a parameter study: the objective file gives the base design, metrics and constraints;
  # the study sweeps its own keys (grid: points per key, both bounds included; or
  # sampling: lhs with points: N and a seed)
  - name: lift-hole-cavity-sweep
    kind: parameter
    objective: balanced.yaml
    sampling: grid
    variables:
      # the cavity from just behind the scoop's foot (22.0 mm) to straddling the CG (27 mm);
      # depth up to 5 mm leaves 3.5 mm of wall
      geometry.cavity.amplitude_mm: {lower: 1.0, upper: 5.0, points: 3}
      geometry.cavity.start_mm: {lower: 22.0, upper: 28.0, points: 2}

  # a Pareto front of the metrics of the objective's pareto section: min separation distance
  # with the pitch at separation <= eps over `points` bounds (docs/optimizer.md)
  - name: conventional-front
    kind: pareto
    objective: conventional-front.yaml
    points: 5
    maxeval: 40                    # per polish of each phase (2 ends + 5 bounds, 4 polishes)
