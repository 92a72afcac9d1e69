# scale-campaign.yaml: the default campaign (default-campaign.yaml) with a 10,000-point Latin
# hypercube study of the petal with holes added in front: about 13,400 evaluations, some 6 s of
# work on one core, to measure how a campaign scales on threads and MPI ranks when the fixed
# cost of starting Open MPI (about 0.36 s here) is small beside the work (docs/performance.md).
#
#   sabot campaign objectives/scale-campaign.yaml --out /tmp/scale --force --jobs 2
#   mpirun -n 2 sabot campaign objectives/scale-campaign.yaml --out /tmp/scale --force
#
# Paths are relative to this file's folder. The tables do not depend on --jobs or the ranks.

name: scale
studies:
  - name: lift-hole-lhs
    kind: parameter
    objective: balanced.yaml
    sampling: lhs
    points: 10000
    seed: 7
    variables:
      geometry.cavity.amplitude_mm: {lower: 1, upper: 5}
      mass.petal_mass_kg: {lower: 0.012, upper: 0.016}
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

  # a Pareto front: min contact time with separation distance <= eps over `points` bounds
  - name: lift-hole-front
    kind: pareto
    objective: balanced.yaml
    points: 2
    maxeval: 40                    # per polish of each phase (2 ends + 2 bounds, 4 polishes)
