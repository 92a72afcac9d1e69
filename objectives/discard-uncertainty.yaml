# Uncertainty of the discard of the conventional sabot (docs/robust.md): the three petals leave
# the muzzle with scattered initial pitch rates and radial velocities (the muzzle blast and the
# obturator's breakage, which the trajectory model leaves out, give each petal its own), and
# the launch Mach number varies from round to round. `sabot uncertainty` runs the discards,
# gives the statistics of the dart's lateral impulse and of every petal metric, and the
# first-order and total Sobol indices of the outputs below.
#
# The spreads are stated engineering assumptions, not measured data: no published scatter of
# sabot-petal initial conditions is available to the project.
name: discard-uncertainty
description: "Conventional petals: scattered initial pitch rates and radial velocities, launch Mach"
design: ../designs/conventional.yaml   # relative to this file's folder

discard:
  petals: 3                  # 120 deg petals at azimuths 0, 120, 240 deg
  mode: contact              # the penalty contact gives the force the dart receives
  output_interval_mm: 0.5    # the resolution the impulse needs (docs/robust.md: convergence)
  gap_reaction: influence    # the gap's load reaches the dart behind the Mach line (default)

shared:
  run.until_downrange_m: 2.0 # every petal has left the dart's influence by 1.6 m

inputs:
  - key: initial.q_degps     # initial pitch rate, deg/s, each petal its own draw
    petals: each
    distribution: normal
    mean: 0
    sd: 100
  - key: initial.w_mps       # initial radial velocity of the CG, m/s (outward positive)
    petals: each
    distribution: truncated-normal
    mean: 0
    sd: 0.2
    min: -0.5
    max: 0.5
  - key: flight.mach         # launch Mach number, one value for the whole round
    petals: all
    distribution: uniform
    half_width: 0.05         # about the design's Mach 3

sampling:
  method: sobol              # Sobol sequence (GSL, Bratley-Fox direction numbers)
  samples: 128               # N; with the sensitivity N (k + 2) = 128 x 9 = 1152 discards (N < 64
                             # gives correlated Sobol dimensions: docs/robust.md)
  seed: 1                    # digital shift of the sequence (0: the plain sequence)

sensitivity:
  enabled: true
  bootstrap: 200
  confidence: 0.95
  outputs:
    - dart_impulse_Ns
    - dart_peak_force_N
    - sabot_contact_time_s
    - petal1.contact_time_s
    - petal1.separation_distance_m
