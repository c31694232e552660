# 2026-12-25, forty-ninth session, this repository's 2-core CPU (Python 3.11, JAX 0.10.2 CPU), code of 0ee1524.
# u4b256 on from segment 2's last checkpoint (11,524,800, 0.2M into tower 4), the same flags, 38 minutes alone.
# (Run from segment 2's working run dir, /work/runs/b49/u4b256; the same checkpoint is kept in ../segment2.)
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 38 --out-dir /work/runs/b49b --resume-from experiments/results/u4b256_cpu_2026-12-25/segment2/u4b256/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "u4b256: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 256 --updates-per-step 4 --capacity 500000 --seed 2 --impl jax"
# Kept here: sweep.md / sweep.json, the run's config, train.log, the metrics after 11,524,800 and its last
# checkpoint (11,838,400). The next segment resumes from experiments/results/u4b256_cpu_2026-12-25/segment3/u4b256/run.
