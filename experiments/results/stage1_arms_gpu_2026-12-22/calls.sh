# The device calls of 2026-12-22, thirty-third session (one H100, warm from the first call to the last),
# tree trimmed (/work/trim.sh on: checkpoints/ and experiments/results/ out of the index), code of ad7227f.
# calls 1-3: warp carried in three parts, as in benchmarks/results/warp_native_ccd_h100_2026-12-22/calls.sh;
# call 3 then ran
python3 benchmarks/env_throughput.py --impls warp --blocks 1 3 6 9 --num-envs 4096 16384 --out $OUT/env_throughput_warp_boxbox.json
python3 benchmarks/scripted_success.py --impl warp --workers 8 --cases pick_and_place:1 pick_and_place:2 tower:2 tower:3 tower:4 tower:5 tower:6 pyramid:6 --out $OUT/scripted_success_warp_boxbox.json
# call 4:
python3 benchmarks/env_throughput.py --impls warp --blocks 1 3 6 9 --num-envs 32768 65536 --out $OUT/env_throughput_warp_boxbox_large.json
# call 5, carry [".whl", "gpu_carry"], gpu_carry/NAME/run.tgz = tar -czf - -C experiments/results/scratch_gpu_2026-12-22 run:
export PYTHONPATH=/tmp/site:$PWD PYTHONUNBUFFERED=1
WHEELS=none MINUTES=8.2 bash experiments/gpu_train_arms.sh scratch \
  "b256u64: --blocks 6 --num-envs 1024 --batch-size 256 --updates-per-step 64 --capacity 2000000 --eval-every 400000" \
  "lr1e3: --blocks 6 --num-envs 1024 --batch-size 1024 --updates-per-step 16 --capacity 2000000 --eval-every 400000 --learning-rate 1e-3" \
  "f035: --blocks 6 --num-envs 1024 --batch-size 1024 --updates-per-step 16 --capacity 2000000 --eval-every 400000 --finger-open 0.035 --resume-new-physics" \
  "warp: --blocks 6 --num-envs 1024 --batch-size 1024 --updates-per-step 16 --capacity 2000000 --eval-every 400000 --impl warp"
# call 6 (8 files come back at most; the last two arms' archives re-packed):
for a in lr1e3 warp; do mkdir -p $OUT/$a; tar -czf $OUT/$a/run.tgz -C /tmp/arms/$a run/config.json run/metrics.jsonl run/train.log run/checkpoints/$(ls /tmp/arms/$a/run/checkpoints | sort -n | tail -1); done
# call 7:
rm -rf /tmp/arms; WHEELS=none MINUTES=8.0 bash experiments/gpu_train_arms.sh scratch \
  "now: --blocks 6 --num-envs 1024 --batch-size 1024 --updates-per-step 16 --capacity 2000000 --eval-every 400000 --impl warp" \
  "old: --blocks 6 --num-envs 1024 --batch-size 1024 --updates-per-step 16 --capacity 2000000 --eval-every 400000 --impl warp --finger-open 0.035 --placed-start-prob 0 --distractor-prob 0 --distractor-air-prob 0 --no-relabel-on-table-only"
# Afterwards, here: warp's "solver iterations limit reached" lines (one per step) and module-load lines
# filtered out of every train.log and segment.log (211-237 MB each before).
