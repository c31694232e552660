# The forty-third session (2026-12-24), after the GPU's calls: one-set-cpu2 went on from the
# H200's 10,222,800 checkpoint (experiments/results/opening_seeds_h200_2026-12-24/one-set-cpu2,
# call 5's run.tgz unpacked in /work/runs/g43) on the 2-core CPU (AMD EPYC, 24 GB; Python 3.11,
# JAX 0.10.2 CPU, mujoco 4.0.1, mujoco-mjx 3.17.0, flax 0.12.8, optax 0.2.9), code of 500ea0c (84f081e adds only results and docs),
# the jax implementation at the CPU preset (16 envs x 1 update of 256), alone on both cores,
# median 159 env-steps/s. From 06:31 UTC for 60 minutes:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 60 --out-dir /work/runs/c43 --resume-from /work/runs/g43/one-set-cpu2/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "one-set-cpu2: --finger-open 0.035 --placed-start-prob 1.0 --tau 0.005 --capacity 500000 --impl jax"
# Kept: the sweep's table (one-set-cpu2/sweep.md, .json), curves.png / .csv of the whole lineage
# from scratch (drawn by the sweep from the full metrics), the run's config, train log, last
# checkpoint and its metrics after 10,222,800 (the records before are in
# opening_seeds_h200_2026-12-24/one-set-cpu2/run, opening_arms_h200_2026-12-24/one-set-cpu2/run,
# one_set_cpu_2026-12-23/one-set-cpu2/run and default_sizes_h200_2026-12-23/one-set-cpu/run).
