# default-campaign.yaml: the project's main campaign. It optimises the three shipped designs
# (one optimisation study each, with the variables that make sense for each), sweeps the
# cavity of the petal with holes, and traces a small contact-time / separation-distance front.
#
#   sabot campaign objectives/default-campaign.yaml --out results/campaign --force
#   sabot campaign objectives/default-campaign.yaml --out results/campaign --resume  # after a kill
#
# Paths are relative to this file's folder. Each study writes results/campaign/<name>/ and one
# row of results/campaign/campaign.csv. Studies and starts run side by side with --jobs N; the
# tables do not depend on N.

name: default

studies:
  # optimisations: an objective file each (starts, seed and maxeval may be overridden here)
  - name: conventional
    kind: optimize
    objective: conventional-balanced.yaml
  - name: lift
    kind: optimize
    objective: lift-balanced.yaml
    starts: 2                      # a second start from a seeded random point in the bounds
  - name: lift-hole
    kind: optimize
    objective: balanced.yaml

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

  # a Pareto front: min contact time with separation distance <= eps over `points` bounds
  - name: lift-hole-front
    kind: pareto
    objective: balanced.yaml
    points: 2
    maxeval: 25                    # per phase (2 ends + 2 bounds)
