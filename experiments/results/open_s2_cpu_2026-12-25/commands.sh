# The forty-fifth session (2026-12-25), after the GPU's calls: open-s2 went on from the
# H200's 6,374,400 checkpoint (experiments/results/curriculum_arms_h200_2026-12-25/open-s2,
# call 5's run.tgz unpacked in /work/runs/g45/c6) on the 2-core CPU (AMD EPYC, 24 GB; Python 3.11,
# JAX 0.10.2 CPU, mujoco 4.0.1, mujoco-mjx 3.17.0, flax 0.12.8, optax 0.2.9), code of 6e77a3f,
# the jax implementation at the CPU preset (16 envs x 1 update of 256), alone on both cores,
# median 166 env-steps/s. From 03:08 UTC for 55 minutes:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 55 --out-dir /work/runs/c45 --resume-from /work/runs/g45/c6/open-s2/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "open-s2: --finger-open 0.035 --placed-start-prob 1.0 --tau 0.005 --opening.steps 5000000 --seed 2 --impl jax"
# Kept: the sweep's table (open-s2/sweep.md, .json), curves.png / .csv of the whole run from
# scratch (drawn by the sweep from the full metrics; its wall-clock counts the GPU's minutes,
# then this CPU's), the run's config, train log, metrics after 6,374,400, its stage-2 end
# (6,476,800) and last checkpoint (6,876,000). The records before are in
# curriculum_arms_h200_2026-12-25/open-s2/run and opening_seeds_h200_2026-12-24/open-s2/run.
# Afterwards, on the same CPU (100 episodes, seed 1, the averaged actor):
# python -m stackjax.evaluate --checkpoint open-s2/run/checkpoints/6476800 --task pick_and_place --blocks 2 --episodes 100 --seed 1 --json > eval_open-s2_6476800.json
