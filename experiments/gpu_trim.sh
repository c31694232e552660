#!/usr/bin/env bash
# Keep checkpoints/ and experiments/results/ (about 50 MB) from travelling to the device
# tool's GPU host, so that a 62 MB part of warp-lang fits its 64 MiB with the code:
#   bash experiments/gpu_trim.sh on    # drop them from the index (the files stay) and ignore them
#   bash experiments/gpu_trim.sh off   # put them back; always before a commit
# Split warp-lang with `split -b 62M WHEEL .wp/pa` and carry one part per call
# (the calls: benchmarks/results/warp_native_ccd_h100_2026-12-22/calls.sh).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
exclude=.git/info/exclude
case ${1:-} in
  on)
    git rm -r -q --cached checkpoints experiments/results
    for path in /checkpoints/ /experiments/results/; do grep -qxF "$path" "$exclude" || echo "$path" >>"$exclude"; done
    ;;
  off)
    sed -i '\#^/checkpoints/$#d; \#^/experiments/results/$#d' "$exclude"
    git reset -q -- checkpoints experiments/results
    ;;
  *)
    echo "usage: bash experiments/gpu_trim.sh on|off" >&2
    exit 2
    ;;
esac
echo "$(git ls-files | wc -l) files in the index"
