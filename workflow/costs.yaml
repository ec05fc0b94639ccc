# The measured cost model (workflow/costs.py), written by
#   python benchmarks/scene_cost.py --measure results/claims --scene workflow/scenes/claims.yaml --exponents results/finite_size workflow/scenes/finite_size.yaml
# seconds_per_unit: the slowest seed per density at N_ref, on one core of the
# machine that ran it; mem_mb: [m0, m1], peak memory m0 + m1 N. An entry with
# hand_entered was typed in from documented job times (it says which); the next
# --measure replaces it.
# N exponents of aqs 2d, import 2d, init 2d, rigidity 2d, series 2d re-measured by
#   python benchmarks/scene_cost.py --rescale workflow/scenes/finite_size.yaml results/finite_size results/finite_size@gamma_max=0.5
source: results/claims
stages:
  aqs:
    2d:
      N_ref: 2000
      jobs: 12
      exponent: 1.125
      exponent_measured: true
      exponent_sizes:
      - 2000
      - 100000
      seconds_per_unit:
        0.79: 0.02255
        0.81: 0.05136
        0.82: 0.07238
      mem_mb:
      - 118.9
      - 0.001039
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 1.121
      exponent_measured: true
      seconds_per_unit:
        0.55: 0.05041
        0.58: 0.04783
        0.61: 0.1152
      mem_mb:
      - 61.9
      - 0.001422
  dem:
    2d:
      N_ref: 2000
      jobs: 3
      exponent: 1.0
      exponent_measured: false
      seconds_per_unit:
        0.79: 0.000359
        0.81: 0.00053
        0.82: 0.001079
      mem_mb:
      - 31.1
      - 0.01554
    3d:
      N_ref: 2000
      jobs: 3
      exponent: 1.0
      exponent_measured: false
      seconds_per_unit:
        0.55: 0.0005165
        0.58: 0.0005125
        0.61: 0.000717
      mem_mb:
      - 31.2
      - 0.01559
  ensemble:
    2d:
      N_ref: 2000
      jobs: 9
      exponent: 1.2
      exponent_measured: false
      seconds_per_unit:
        0.79: 0.1487
        0.81: 0.7188
        0.82: 5.168
      mem_mb:
      - 47.3
      - 0.02363
    3d:
      N_ref: 2000
      jobs: 9
      exponent: 1.2
      exponent_measured: false
      seconds_per_unit:
        0.55: 0.22
        0.58: 0.65
        0.61: 3.735
      mem_mb:
      - 51.8
      - 0.0259
  forces_mu1:
    2d:
      N_ref: 2000
      jobs: 9
      exponent: 1.2
      exponent_measured: false
      hand_entered: the claims scene's 2D mu = 1 runs of 2026-12-17 (9 jobs), from
        the CPU seconds per run in docs/results.md (slowest 3, 8, 389 s at phi 0.79,
        0.81, 0.82) over 61 frames; their benchmark files were lost before they were
        measured in
      seconds_per_unit:
        0.79: 0.04918
        0.81: 0.1311
        0.82: 6.377
      mem_mb:
      - 59.5
      - 0.02975
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 1.2
      exponent_measured: false
      hand_entered: the claims scene's 3D mu = 1 runs of 2026-12-17 (21 jobs, 9 at
        N = 2000), from the CPU seconds per N = 2000 run in docs/results.md (slowest
        5 and 964 s at phi 0.55 and 0.61) over 101 frames; 0.58 is the earlier measured
        2 jobs' (above the documented 9 s); the benchmark files were lost before they
        were measured in
      seconds_per_unit:
        0.55: 0.0495
        0.58: 0.1233
        0.61: 9.545
      mem_mb:
      - 61.2
      - 0.03062
  forces_muinf:
    2d:
      N_ref: 2000
      jobs: 9
      exponent: 1.2
      exponent_measured: false
      seconds_per_unit:
        0.79: 0.07803
        0.81: 2.629
        0.82: 1.511
      mem_mb:
      - 55.9
      - 0.02794
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 0.961
      exponent_measured: true
      seconds_per_unit:
        0.55: 0.1389
        0.58: 6.585
        0.61: 5.474
      mem_mb:
      - 80.7
      - 0.09713
  import:
    2d:
      N_ref: 2000
      jobs: 12
      exponent: 0.852
      exponent_measured: true
      exponent_sizes:
      - 2000
      - 100000
      hand_entered: mem_mb, from benchmarks/import_memory.py after the import began to
        stream its frames (2026-12-18); peak 114 MB at N = 2000 (350 frames), 227 MB at
        10^5 (160 frames, +0.26 MB per further frame), so 350 MB at 10^5 for 600 frames;
        the measured line before (8.6 GB at 10^5) held every frame in memory
      seconds_per_unit:
        0.79: 0.01639
        0.81: 0.01864
        0.82: 0.02025
      mem_mb:
      - 109.2
      - 0.00241
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 0.778
      exponent_measured: true
      hand_entered: mem_mb, from benchmarks/import_memory.py after the import began to
        stream its frames (2026-12-18); peak 125 MB at N = 256 and 128 MB at 2000, 700
        frames each (130 MB for a real N = 2000 run of 701 frames, 608 MB before)
      seconds_per_unit:
        0.55: 0.02238
        0.58: 0.02729
        0.61: 0.03385
      mem_mb:
      - 124.3
      - 0.00287
  init:
    2d:
      N_ref: 2000
      jobs: 12
      exponent: 1.133
      exponent_measured: true
      exponent_sizes:
      - 2000
      - 100000
      seconds_per_unit:
        0.79: 0.0001823
        0.81: 0.0002189
        0.82: 0.0002045
      mem_mb:
      - 117.4
      - 0.0006478
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 1.036
      exponent_measured: true
      seconds_per_unit:
        0.55: 0.0002547
        0.58: 0.0002632
        0.61: 0.0002666
      mem_mb:
      - 61.4
      - 0.000367
  rigidity:
    2d:
      N_ref: 2000
      jobs: 12
      exponent: 0.827
      exponent_measured: true
      exponent_sizes:
      - 2000
      - 100000
      hand_entered: mem_mb, measured after the pebble game began to read one network
        frame at a time (2026-12-18); peak 268 MB at N = 2000 (351 frames), 376 / 453 MB
        at 10^5 (51 / 251 frames), so ~590 MB at 10^5 for 600 frames (5.6 GB for 501
        before)
      seconds_per_unit:
        0.79: 0.02403
        0.81: 0.03667
        0.82: 0.02454
      mem_mb:
      - 261.4
      - 0.00329
  series:
    2d:
      N_ref: 2000
      jobs: 12
      exponent: 0.79
      exponent_measured: true
      exponent_sizes:
      - 2000
      - 100000
      hand_entered: mem_mb, measured after the series began to read one network frame at
        a time (2026-12-18); peak 88 MB at N = 2000 (351 frames), 133 MB at 10^5 (501
        frames; 3.5 GB before)
      seconds_per_unit:
        0.79: 0.009817
        0.81: 0.008469
        0.82: 0.009285
      mem_mb:
      - 87.1
      - 0.00046
    3d:
      N_ref: 2000
      jobs: 21
      exponent: 0.037
      exponent_measured: true
      hand_entered: mem_mb, measured after the series began to read one network frame at
        a time (2026-12-18); peak 101 MB at N = 256 and 103 MB at 2000, 701 frames each
      seconds_per_unit:
        0.55: 0.005827
        0.58: 0.006402
        0.61: 0.005962
      mem_mb:
      - 100.9
      - 0.00082
