# The paper scenario with a seeded Gauss-Markov current around the paper's mean.
extends: paper
name: gauss_markov
current: !GaussMarkovCurrent
  mean_W: [0.2, 0.1, 0.0]
  time_constant: 20.0
  stddev: [0.03, 0.03, 0.0]
  max_deviation: [0.1, 0.1, 0.0]
  sample_period: 0.1
