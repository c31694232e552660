# The forty-second session (2026-12-24), code of a1dacca; no device machine came (fourteen tries
# from 02:50 to 04:36 UTC, none of either kind: 1,486 of the 1,800 device seconds spent on them).
# This 2-core CPU (x86-64, Python 3.11; jax 0.10.2, mujoco 4.0.1, mujoco-mjx 3.17.0, flax 0.12.8,
# optax 0.2.9, the jax implementation), alone, from 02:56 UTC for 90 minutes: `open` from the
# forty-first session (opening_arms_h200_2026-12-24/open, 4,761,600, S2 with tau 0.005 in its
# opening at 1,024 x 16 x 4,096) went on at the CPU preset with the opening off and every goal
# relabelled (--no-relabel-on-table-only), unpacked from gpu_carry/open/run.tgz into /work/runs/g41:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 90 --out-dir /work/runs/c42 --resume-from /work/runs/g41/open/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "open-all-cpu: --finger-open 0.035 --placed-start-prob 1.0 --tau 0.005 --capacity 500000 --impl jax --opening.steps 0 --no-relabel-on-table-only"
# Kept: the sweep's table (open-all-cpu/sweep.md), the run's config, train.log, its metrics
# from the carried checkpoint on, and its last checkpoint. Then, in this folder:
# (from a copy holding open-all-cpu/checkpoints/{5300000,5681200}: 5300000 was read during the run and is not kept)
JAX_PLATFORMS=cpu python ../explore_arms_gpu_2026-12-22/free_grasp_trace.py open-all-cpu/checkpoints/5300000 open-all-cpu/checkpoints/5681200 > free_grasp_trace.txt
JAX_PLATFORMS=cpu python -m stackjax.plot ../opening_arms_h200_2026-12-24/open-cpu/run open-all-cpu/run --out curves.png
