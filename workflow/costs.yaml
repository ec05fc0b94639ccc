# The measured cost model (workflow/costs.py), written by
#   python benchmarks/scene_cost.py --measure results/claims --scene workflow/scenes/claims.yaml
# seconds_per_unit: the slowest seed per density at N_ref, on one core of the
# machine that ran it; mem_mb: [m0, m1], peak memory m0 + m1 N.
source: results/claims
stages:
  aqs:
    3d:
      N_ref: 2000
      jobs: 1
      exponent: 1.04
      exponent_measured: false
      seconds_per_unit:
        0.58: 0.06716
      mem_mb:
      - 31.8
      - 0.01588
  import:
    3d:
      N_ref: 2000
      jobs: 1
      exponent: 1.0
      exponent_measured: false
      seconds_per_unit:
        0.58: 0.05209
      mem_mb:
      - 540.3
      - 0.2701
  init:
    3d:
      N_ref: 2000
      jobs: 5
      exponent: 1.0
      exponent_measured: false
      seconds_per_unit:
        0.55: 154.0
        0.58: 170.4
        0.61: 177.2
      mem_mb:
      - 31.0
      - 0.01551
