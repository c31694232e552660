# 2026-12-25, forty-sixth session, this repository's 2-core CPU (Python 3.11, JAX 0.10.2 CPU), code of e0d344b
# (the per-stage placed starts: towers 0.5, pick-and-place 1.0, by default). From b1024's pick-and-place 2 end
# (experiments/results/curriculum_arms_h100_2026-12-25/b1024, 8,396,800), one update of 1,024 per 64 env steps:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 75 --out-dir /work/runs/b46 --resume-from experiments/results/curriculum_arms_h100_2026-12-25/b1024/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "b64: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 1024 --updates-per-step 1 --capacity 500000 --seed 2 --impl jax"
# Kept here: sweep.md / sweep.json, curves (from the carried metrics' start), the run's config, train.log, the metrics
# after 8,396,800 and its last checkpoint (9,272,000). Then (100 episodes, seed 1, the averaged actor):
python -m stackjax.evaluate --checkpoint experiments/results/b64_cpu_2026-12-25/b64/run/checkpoints/9272000 --task tower --blocks 2 --episodes 100 --seed 1 --json > experiments/results/b64_cpu_2026-12-25/eval_b64_9272000_tower2.json
# The second segment (segment2/: sweep table, config, log, metrics after 9,272,000, the tower-2 end 9,404,800
# and the last checkpoint 9,606,400), code of the LOG commit before it:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 30 --out-dir /work/runs/b46b --resume-from /work/runs/b46/b64 --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "b64: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 1024 --updates-per-step 1 --capacity 500000 --seed 2 --impl jax"
python -m stackjax.evaluate --checkpoint experiments/results/b64_cpu_2026-12-25/segment2/b64/run/checkpoints/9404800 --task tower --blocks 2 --episodes 100 --seed 1 --json > experiments/results/b64_cpu_2026-12-25/segment2/eval_b64_9404800_tower2.json
# The third segment (segment3/: sweep table, curves from 9,272,000, config, log, metrics after 9,606,400
# and the last checkpoint 10,396,800), code of 0e984a6, CI beside it for its first 25 minutes:
JAX_PLATFORMS=cpu python experiments/sweep.py --minutes 125 --out-dir /work/runs/b47 --resume-from experiments/results/b64_cpu_2026-12-25/segment2/b64/run --common="--preset cpu --blocks 6 --eval-every 100000 --eval-episodes 64" --runs "b64: --finger-open 0.035 --tau 0.005 --num-envs 64 --batch-size 1024 --updates-per-step 1 --capacity 500000 --seed 2 --impl jax"
JAX_PLATFORMS=cpu python -m stackjax.plot /work/runs/b47/b64 --out experiments/results/b64_cpu_2026-12-25/segment3/curves.png
python experiments/failure_modes.py --checkpoint experiments/results/b64_cpu_2026-12-25/segment3/b64/run/checkpoints/10396800 --cases tower:3 --episodes 100 --seed 1 --out-dir experiments/results/b64_cpu_2026-12-25/segment3/failure_modes_tower3_10396800
python experiments/failure_modes.py --checkpoint experiments/results/b64_cpu_2026-12-25/segment2/b64/run/checkpoints/9606400 --cases tower:3 --episodes 100 --seed 1 --out-dir experiments/results/b64_cpu_2026-12-25/segment3/failure_modes_tower3_9606400
