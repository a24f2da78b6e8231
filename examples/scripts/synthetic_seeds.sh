#!/usr/bin/env bash
# The synthetic sequences over many seeds: single runs swing between 0.3 and
# 6 % of path with any change to when features are promoted, so a default is
# judged over seeds, not one run (docs/results.md, "A depth the parallax
# measured"). Hand-held seeds 1-10, the rail and the panel from 4 s seeds 1-5,
# each with the 1-point RANSAC validator (the library default) and HOHCT, 2
# grey levels of sensor noise.
#
#   examples/scripts/synthetic_seeds.sh <didslam> [extra didslam run args]
#
# Prints, per sequence and validator, the median and worst ATE raw in % of
# path and how many runs are under 1 %, of the runs that wrote a summary (a run
# that failed is missing from the count). 40 runs, ~40 s on 2 idle cores. The
# runs' folders are in a temporary directory, removed at the end.
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 <didslam> [extra didslam run args]" >&2
  exit 2
fi
tool="$1"
shift
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

run() {  # run <name> <seed> <validator> [args]
  local name="$1" seed="$2" validator="$3"
  shift 3
  "${tool}" run --quiet --noise 2 --seed "${seed}" --validator "${validator}" "$@" ${extra[@]+"${extra[@]}"} \
    --out "${work}/${name}-${validator}-${seed}" > /dev/null 2>&1
}
extra=("$@")
for seed in 1 2 3 4 5 6 7 8 9 10; do
  run hand-held "${seed}" onepoint --trajectory handheld &
  run hand-held "${seed}" hohct --trajectory handheld
  wait
done
for seed in 1 2 3 4 5; do
  run rail "${seed}" onepoint &
  run rail "${seed}" hohct
  wait
  run panel-4s "${seed}" onepoint --moving-object-start 4 &
  run panel-4s "${seed}" hohct --moving-object-start 4
  wait
done

printf "%-24s %8s %8s %10s\n" run median worst "under 1 %"
for name in hand-held rail panel-4s; do
  for validator in onepoint hohct; do
    for s in "${work}/${name}-${validator}-"*/summary.txt; do
      awk '/^ATE raw/ { gsub(/\(/, "", $5); print $5 }' "${s}" 2>/dev/null || true
    done | sort -g | awk -v run="${name}, ${validator}" '
      { a[NR] = $1; if ($1 < 1) under++ }
      END {
        if (NR == 0) { printf "%-24s %8s\n", run, "no runs"; exit }
        med = NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2
        printf "%-24s %8.2f %8.2f %7d/%d\n", run, med, a[NR], under, NR
      }'
  done
done
