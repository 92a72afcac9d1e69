# small-uq.yaml: a small uncertainty file for the tests (not a shipped one): the petal with holes
# over 0.5 m, each petal's initial pitch rate drawn from a normal distribution, 8 Latin-hypercube
# samples (0.1 s of discards). tests/cli_journal.sh makes it an uncertainty study of a campaign.
name: small
design: ../../designs/lift-hole.yaml
discard: {output_interval_mm: 2}
shared: {run.until_downrange_m: 0.5}
inputs:
  - {key: initial.q_degps, petals: each, distribution: normal, mean: 0, sd: 300}
sampling: {method: lhs, samples: 8, seed: 5}
