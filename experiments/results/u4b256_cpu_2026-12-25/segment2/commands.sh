# 2026-12-25, forty-ninth session, this repository's 2-core CPU (Python 3.11, JAX 0.10.2 CPU), code of eeb2f3a.
# u4b256 (64 envs x 4 updates of 256 per vectorised step: one update of 256 per 16 env steps) goes on from the
# forty-eighth session's 10,681,600 (tower 3 at 40.6 % of 64), the same flags, 95 minutes. For its first 10
# minutes the CPU also ran two runs of tests/test_xla_cpu.py's rollout script (the scheduler-flag check, LOG).
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 95 --out-dir /work/runs/b49 --resume-from experiments/results/u4b256_cpu_2026-12-25/u4b256/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "u4b256: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 256 --updates-per-step 4 --capacity 500000 --seed 2 --impl jax"
# Kept here: sweep.md / sweep.json, the run's config, train.log, the metrics after 10,681,600, its tower-3 end
# (11,320,000) and its last checkpoint (11,524,800). Curves of the whole resumed run (from 9,606,400):
JAX_PLATFORMS=cpu python -m stackjax.plot /work/runs/b49/u4b256 --out experiments/results/u4b256_cpu_2026-12-25/segment2/curves.png
# 100 episodes, seed 1, the averaged actor (run on /work/runs/b49; the same checkpoints are kept here):
JAX_PLATFORMS=cpu python experiments/failure_modes.py --checkpoint experiments/results/u4b256_cpu_2026-12-25/segment2/u4b256/run/checkpoints/11320000 --cases tower:3 --episodes 100 --seed 1 --out-dir experiments/results/u4b256_cpu_2026-12-25/segment2/failure_modes_tower3_11320000
JAX_PLATFORMS=cpu python experiments/failure_modes.py --checkpoint experiments/results/u4b256_cpu_2026-12-25/segment2/u4b256/run/checkpoints/11524800 --cases tower:4 --episodes 100 --seed 1 --out-dir experiments/results/u4b256_cpu_2026-12-25/segment2/failure_modes_tower4_11524800
