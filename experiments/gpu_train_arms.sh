#!/usr/bin/env bash
# Several ways to continue one run, side by side on one GPU of the device tool: each arm
# is a `gpu_train_segment.sh` segment with its own flags, run directory and share of the
# card's memory, and every arm's segments resume its own run (warm machine, else the
# carried gpu_carry/NAME/run.tgz, else START_RUN_DIR).
#
#   MINUTES=8 bash experiments/gpu_train_arms.sh START_RUN_DIR "base: --blocks 6" "lr1e4: --blocks 6 --learning-rate 1e-4"
#
# with carry [".whl"] (add "gpu_carry" when the machine may have gone cold). Arm NAME's
# run comes back as $OUT/NAME/run.tgz (its train.log holds the segment's output), the
# card as $OUT/card.txt: one file per arm, so that seven arms fit the device tool's eight
# files. Copy run.tgz to gpu_carry/NAME/run.tgz for the next call. WHEELS=none skips the
# install; for --impl warp, copy the .wp parts to /tmp/wp/ first (gpu_wheels.sh).
set -uo pipefail
[ $# -ge 2 ] || { echo "usage: MINUTES=8 bash experiments/gpu_train_arms.sh START_RUN_DIR \"NAME: FLAGS\"..." >&2; exit 2; }
start=$1
shift
. experiments/gpu_wheels.sh  # once for all arms
export WHEELS=none
out=${OUT:?the device tool sets OUT}
XLA_PYTHON_CLIENT_MEM_FRACTION=$(python3 -c "print(f'{0.9 / $#:.3f}')")
export XLA_PYTHON_CLIENT_MEM_FRACTION
mkdir -p /tmp/arms
pids=()
for arm in "$@"; do
  name=${arm%%:*}
  read -ra flags <<<"${arm#*:}"
  mkdir -p "$out/$name"
  rm -f "/tmp/arms/$name/resumed_at"  # a warm machine's, from the call before
  OUT=$out/$name SEGMENT_ROOT=/tmp/arms/$name CARRIED=gpu_carry/$name/run.tgz \
    bash experiments/gpu_train_segment.sh "$start" "${flags[@]}" >"/tmp/arms/$name.log" 2>&1 &
  pids+=($!)
done
codes=()
for pid in "${pids[@]}"; do wait "$pid"; codes+=($?); done  # in the arms' order
for arm in "$@"; do
  name=${arm%%:*}
  mv "$out/$name/card.txt" "$out/card.txt"
  tail -3 "/tmp/arms/$name.log"
done
# One table of the arms, as experiments/sweep.py prints: only this segment's evaluations.
python3 - "${codes[*]}" "$@" <<'PY'
import pathlib, sys
sys.path.insert(0, "experiments")
from sweep import markdown, parse_run, summarise
rows = []
for code, arm in zip(sys.argv[1].split(), sys.argv[2:], strict=True):
    name, flags = parse_run(arm)
    segment = pathlib.Path("/tmp/arms") / name
    start = segment / "resumed_at"  # absent if the segment failed before training
    rows.append(summarise(name, flags, segment / "run", int(code), int(start.read_text()) if start.exists() else 0))
print(markdown(rows), end="")
PY
for code in "${codes[@]}"; do [ "$code" = 0 ] || exit 1; done
