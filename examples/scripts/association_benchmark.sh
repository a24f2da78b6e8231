#!/usr/bin/env bash
# Records the association problems of real and synthetic runs and replays
# them through every validator (issue 14, item 4): `didslam run
# --dump-problems` on each real sequence of a data folder (library defaults)
# and on the synthetic outlier scenarios (the moving panel from 0 s and from
# 4 s, and the hand-held camera, --noise 2, seeds 1-3), then
# didslam_bench_recorded_problems on each set, printing per method and per r
# the count, the agreement with brute force (m <= 14) or JCBB, and the median
# and worst microseconds. The problems are generated into a temporary folder,
# never kept (nothing of ../shared is copied).
#   examples/scripts/association_benchmark.sh [<didslam> [<bench> [<data dir>]]]
# Defaults: build/examples/tool/didslam,
# build/examples/bench/didslam_bench_recorded_problems, ../shared/data.
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
bench="${2:-build/examples/bench/didslam_bench_recorded_problems}"
data="${3:-../shared/data}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

record() {  # record NAME ARGS...: one run's problems into ${work}/NAME.problems
  local name="$1"
  shift
  "${tool}" run "$@" --quiet --out "${work}/${name}" --dump-problems "${work}/${name}.problems" \
    > "${work}/${name}.log" 2>&1 || { echo "run ${name} failed: $(tail -n 1 "${work}/${name}.log")" >&2; exit 1; }
}

real=()
if [ -d "${data}" ]; then
  for seq in "${data}"/*/; do
    seq="${seq%/}"
    name="$(basename "${seq}")"
    [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
    record "${name}" --dataset "${seq}"
    real+=("${work}/${name}.problems")
  done
else
  echo "(no data folder ${data}: synthetic problems only)"
fi
synthetic=()
for seed in 1 2 3; do
  record "panel0_${seed}" --moving-object-start 0 --noise 2 --seed "${seed}"
  record "panel4_${seed}" --moving-object-start 4 --noise 2 --seed "${seed}"
  record "handheld_${seed}" --trajectory handheld --noise 2 --seed "${seed}"
  synthetic+=("${work}/panel0_${seed}.problems" "${work}/panel4_${seed}.problems" "${work}/handheld_${seed}.problems")
done

for f in "${real[@]}"; do
  echo
  echo "### $(basename "${f}" .problems)"
  "${bench}" "${f}"
done
echo
echo "### synthetic outlier scenarios (panel from 0 s and 4 s, hand-held; seeds 1-3)"
"${bench}" "${synthetic[@]}"
