# 2026-12-25, forty-eighth session, this repository's 2-core CPU (Python 3.11, JAX 0.10.2 CPU), code of fd8fc62.
# From the forty-sixth session's CPU look (experiments/results/b64_cpu_2026-12-25/segment2, 9,606,400, 0.2M into
# tower 3), the same 16 samples per env step as b64's segment 3 (one update of 1,024 per 64 env steps) split into
# four updates of 256 per vectorised step of 64 envs: one update of 256 per 16 env steps. Alone on the CPU for 110 minutes.
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 110 --out-dir /work/runs/b48 --resume-from experiments/results/b64_cpu_2026-12-25/segment2/b64/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "u4b256: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 256 --updates-per-step 4 --capacity 500000 --seed 2 --impl jax"
# Kept here: sweep.md / sweep.json, the run's config, train.log, the metrics after 9,606,400 and its last checkpoint
# (10,681,600). The two tower-3 runs side by side (b64: segment 3, one update of 1,024 per 64 env steps):
mkdir /tmp/cmp && ln -s $PWD/experiments/results/b64_cpu_2026-12-25/segment3/b64/run /tmp/cmp/b64 && ln -s $PWD/experiments/results/u4b256_cpu_2026-12-25/u4b256/run /tmp/cmp/u4b256
JAX_PLATFORMS=cpu python -m stackjax.plot /tmp/cmp/b64 /tmp/cmp/u4b256 --out experiments/results/u4b256_cpu_2026-12-25/curves_b64_vs_u4b256.png
# 100 episodes, seed 1, the averaged actor (run from /work/runs/b48; the same checkpoint is kept here):
JAX_PLATFORMS=cpu python experiments/failure_modes.py --checkpoint experiments/results/u4b256_cpu_2026-12-25/u4b256/run/checkpoints/10681600 --cases tower:3 --episodes 100 --seed 1 --out-dir experiments/results/u4b256_cpu_2026-12-25/failure_modes_tower3_10681600
