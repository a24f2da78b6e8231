#!/usr/bin/env bash
# The spread of the library defaults on the real sequences over nine
# perturbed process noises, run by run: `didslam run` with sigma_a in
# {1.5, 2, 2.5} m/s² and sigma_alpha in {3.5, 4.5, 5.5} rad/s² (the
# defaults 2 / 4.5 in the middle), and a rolling-shutter sequence once more
# with its readout (as real_data_table.sh). One Markdown row per sequence:
# each run's ATE without alignment in % of path and the per cent of frames
# tracked ("ok"), then how many runs were tracked to the end. The study
# behind docs/results.md, "Fast motion"; about two minutes on two cores.
#   examples/scripts/noise_spread.sh [<didslam> [<data dir>]]
# Defaults: build/examples/tool/didslam, ../shared/data.
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

readout_of() { case "$1" in tum_fr1_*) echo 0.03 ;; *) echo "" ;; esac; }

runs=""
for seq in "${data}"/*/; do
  seq="${seq%/}"
  [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
  runs="${runs} ${seq}|"
  r="$(readout_of "$(basename "${seq}")")"
  [ -n "${r}" ] && runs="${runs} ${seq}|${r}"
done

header="| sequence |"
rule="|---|"
for sa in 1.5 2 2.5; do for al in 3.5 4.5 5.5; do
  header="${header} ${sa} / ${al} |"; rule="${rule}---|"
done; done
echo "${header} tracked to the end |"
echo "${rule}---|"
for run in ${runs}; do
  seq="${run%|*}" readout="${run#*|}"
  name="$(basename "${seq}")"
  extra=()
  label="${name}"
  if [ -n "${readout}" ]; then extra=(--readout-s "${readout}"); label="${name}, readout ${readout} s"; fi
  row="| ${label} |"
  full=0
  for sa in 1.5 2 2.5; do
    for al in 3.5 4.5 5.5; do
      out="${work}/${name}-${readout}-${sa}-${al}"
      printf 'sigma_a = %s\nsigma_alpha = %s\n' "${sa}" "${al}" > "${out}.conf"
      if ! "${tool}" run --dataset "${seq}" "${extra[@]}" --config "${out}.conf" --out "${out}" \
          --quiet > /dev/null 2>&1; then
        row="${row} failed |"; continue
      fi
      ate=$(awk '/^ATE raw/ {gsub(/\(/, "", $5); print $5}' "${out}/summary.txt")
      ok=$(awk -F, 'NR > 1 {n++; if ($4 == "ok") k++} END {printf "%.0f", 100 * k / (n - 1)}' \
        "${out}/frames.csv")
      not_ok=$(awk -F, 'NR > 2 && $4 != "ok" {n++} END {print n + 0}' "${out}/frames.csv")
      [ "${not_ok}" -le 1 ] && full=$((full + 1))
      row="${row} ${ate} % / ${ok} |"
    done
  done
  echo "${row} ${full} of 9 |"
done
