# robust-campaign.yaml: the conventional petal against the lift petal under one uncertainty
# file (objectives/discard-uncertainty.yaml: scattered initial pitch rates and radial
# velocities of each petal, launch Mach): how hard the discard pushes the dart sideways (the
# mean and 95th percentile of its lateral impulse) and how often a petal touches it.
#
#   sabot campaign objectives/robust-campaign.yaml --out results/robust --jobs 2
#
# Each study runs the discards of `samples` Sobol points (with the file's sensitivity: the
# Saltelli design, samples x (inputs + 2) discards) and writes what `sabot uncertainty`
# writes into its folder; campaign.csv compares them (docs/robust.md).
name: robust-campaign

studies:
  - name: conventional
    kind: uncertainty
    uncertainty: discard-uncertainty.yaml
    design: ../designs/conventional.yaml
    samples: 64
    sensitivity: false           # statistics only (the file asks for the indices)
  - name: lift
    kind: uncertainty
    uncertainty: discard-uncertainty.yaml
    design: ../designs/lift.yaml
    samples: 64
    sensitivity: false           # statistics only (the file asks for the indices)
  # robust optimisation (objectives/lift-robust.yaml): the lift petal's scoop position and
  # angle for the least mean + 2 sd of the lateral impulse, on 8 common Sobol points
  - name: lift-robust
    kind: optimize
    objective: lift-robust.yaml
