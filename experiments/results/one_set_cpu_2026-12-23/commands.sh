# The fortieth session (2026-12-23): no device machine came (tries every few minutes from 20:58 to 22:16 UTC,
# 1,426 of the 1,800 device seconds spent on them), so this ran on the 2-core CPU
# (AMD EPYC, 24 GB; JAX 0.10.2 CPU, mujoco 4.0.1, mujoco-mjx 3.17.0, flax 0.12.8, optax 0.2.9),
# code of 0c2e705, the jax implementation, alone on both cores but for this session's
# tests (median 152 env-steps/s). From 21:13 UTC for 110 minutes:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 110 --out-dir /work/runs/oscpu2 --resume-from experiments/results/default_sizes_h200_2026-12-23/one-set-cpu/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "one-set-cpu2: --finger-open 0.035 --placed-start-prob 1.0 --tau 0.005 --capacity 500000 --impl jax"
# Kept: the sweep's table (one-set-cpu2/sweep.md, .json), curves.png / .csv of the whole lineage from scratch
# (drawn by the sweep from the full metrics), the run's config, train log, last checkpoint and
# its metrics after 4,286,000 (the records before are default_sizes_h200_2026-12-23/one-set-cpu/run/metrics.jsonl).
JAX_PLATFORMS=cpu python experiments/results/explore_arms_gpu_2026-12-22/free_grasp_trace.py one-set-cpu2/run/checkpoints/5179600 > free_grasp_trace.txt
