# The forty-fifth session (2026-12-25): s2-lr's 16,715,200 (tower 3, trained at --placed-start-prob 1.0)
# went on at --placed-start-prob 0.5 on the 2-core CPU (AMD EPYC, 24 GB; Python 3.11, JAX 0.10.2 CPU,
# mujoco 4.0.1, mujoco-mjx 3.17.0, flax 0.12.8, optax 0.2.9), code of 7ba40b0, the jax implementation
# at the CPU preset (16 envs x 1 update of 256), alone on both cores, median 147 env-steps/s.
# From 04:40 UTC for 24 minutes:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 24 --out-dir /work/runs/p45 --resume-from experiments/results/curriculum_arms_h200_2026-12-25/s2-lr/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "s2-p05: --finger-open 0.035 --placed-start-prob 0.5 --learning-rate 1e-4 --impl jax"
# Kept: the sweep's table (s2-p05/sweep.md, .json), the run's config, train log, metrics after
# 16,715,200 and last checkpoint (16,906,400). Then, on the same CPU (72 s):
python experiments/failure_modes.py --checkpoint experiments/results/s2_p05_cpu_2026-12-25/s2-p05/run/checkpoints/16906400 --cases tower:3 --episodes 100 --seed 1 --out-dir experiments/results/s2_p05_cpu_2026-12-25/failure_modes
