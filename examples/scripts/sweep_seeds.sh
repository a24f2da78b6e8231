#!/usr/bin/env bash
# The drone's sweep (`didslam run --trajectory sweep`) over many seeds: the
# view turns from the front wall to either side wall and back, so the map is
# replaced several times and the metric scale of the start must pass from one
# generation of features to the next, as on a drone's flight (docs/results.md,
# "A drone's sweep"). Seeds 1-10, 450 frames (30 s) each, 2 grey levels of
# sensor noise, with the 1-point RANSAC validator (the library default), HOHCT
# and JCBB.
#
#   examples/scripts/sweep_seeds.sh <didslam> [extra didslam run args]
#
# Prints, per validator, the median and worst ATE raw in % of path, how many
# runs are under 1 %, and the median and lowest Sim(3) scale (1 = the scale
# held; a collapsed scale is near 0), of the runs that wrote a summary (a run
# that failed is missing from the count). 30 runs, about 2 minutes on 2 idle
# cores. The runs' folders are in a temporary directory, removed at the end.
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 <didslam> [extra didslam run args]" >&2
  exit 2
fi
tool="$1"
shift
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
extra=("$@")
validators="onepoint hohct jcbb"

run() {  # run <seed> <validator>
  "${tool}" run --quiet --trajectory sweep --max-frames 450 --noise 2 --seed "$1" --validator "$2" \
    ${extra[@]+"${extra[@]}"} --out "${work}/$2-$1" > /dev/null 2>&1
}
for seed in 1 2 3 4 5 6 7 8 9 10; do
  for validator in ${validators}; do
    run "${seed}" "${validator}" &
  done
  wait
done

printf "%-10s %8s %8s %10s %13s %13s\n" validator median worst "under 1 %" "median scale" "lowest scale"
for validator in ${validators}; do
  for s in "${work}/${validator}-"*/summary.txt; do
    awk '/^ATE raw/ { gsub(/\(/, "", $5); ate = $5 } /^ATE Sim\(3\)/ { scale = $7 }
         END { if (ate != "") print ate, scale }' "${s}" 2>/dev/null || true
  done | awk -v run="${validator}" '
    { ate[NR] = $1; scale[NR] = $2; if ($1 < 1) under++ }
    function median(a, n,    i, j, t) {
      for (i = 2; i <= n; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    END {
      if (NR == 0) { printf "%-10s %8s\n", run, "no runs"; exit }
      m = median(ate, NR); worst = ate[NR]
      ms = median(scale, NR); low = scale[1]
      printf "%-10s %8.2f %8.2f %7d/%d %13.3f %13.3f\n", run, m, worst, under, NR, ms, low
    }'
done
