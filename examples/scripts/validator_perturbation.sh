#!/usr/bin/env bash
# How robust a validator's result on the real sequences is: `didslam run` with
# the library defaults except sigma_a in {1.8, 2, 2.2} m/s² and sigma_alpha in
# {4, 4.5, 5} rad/s² (nine settings around the defaults 2 / 4.5), per sequence
# and validator; prints one Markdown row each: the mean, least and largest ATE
# without alignment in % of path over the nine runs, and how many of them
# tracked every frame but the metric start ("ok"). The study behind the
# default validator (docs/results.md, "Choosing the default validator");
# about a minute on two cores.
#   examples/scripts/validator_perturbation.sh [<didslam> [<data dir> [<validators>]]]
# Defaults: build/examples/tool/didslam, ../shared/data, "onepoint hohct".
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
validators="${3:-onepoint hohct}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

echo "| sequence | validator | ATE raw % of path: mean | least | largest | runs tracked to the end |"
echo "|---|---|---|---|---|---|"
for seq in "${data}"/*/; do
  seq="${seq%/}"
  name="$(basename "${seq}")"
  [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
  for v in ${validators}; do
    : > "${work}/pcts"
    full=0
    for sa in 1.8 2 2.2; do
      for al in 4 4.5 5; do
        out="${work}/${name}-${v}-${sa}-${al}"
        printf 'sigma_a = %s\nsigma_alpha = %s\n' "${sa}" "${al}" > "${out}.conf"
        "${tool}" run --dataset "${seq}" --validator "${v}" --config "${out}.conf" \
          --out "${out}" --quiet > /dev/null 2>&1
        awk '/^ATE raw/ {gsub(/\(/, "", $5); print $5}' "${out}/summary.txt" >> "${work}/pcts"
        not_ok=$(awk -F, 'NR > 2 && $4 != "ok" {n++} END {print n + 0}' "${out}/frames.csv")
        [ "${not_ok}" = 0 ] && full=$((full + 1))
      done
    done
    awk -v s="${name}" -v v="${v}" -v f="${full}" 'NR == 1 {lo = $1; hi = $1}
      {t += $1; if ($1 < lo) lo = $1; if ($1 > hi) hi = $1}
      END {printf "| %s | %s | %.2f | %.2f | %.2f | %d / %d |\n", s, v, t / NR, lo, hi, f, NR}' "${work}/pcts"
  done
done
