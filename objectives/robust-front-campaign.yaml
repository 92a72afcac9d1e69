# robust-front-campaign.yaml: the robust Pareto front of the lift petal, its mean lateral
# impulse on the dart (over the draws of discard-uncertainty.yaml) against its separation
# distance (objectives/lift-robust-front.yaml; docs/optimizer.md, "Reading a front").
#
#   sabot campaign objectives/robust-front-campaign.yaml --out results/robust-front --jobs 2
#
# Each evaluation runs one trajectory and 8 discards (3 petals each): slower per point than the
# default campaign's front; the study's summary.json says whether the two conflict.
name: robust-front

studies:
  - name: lift-robust-front
    kind: pareto
    objective: lift-robust-front.yaml
