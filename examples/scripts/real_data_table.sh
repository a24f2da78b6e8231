#!/usr/bin/env bash
# Runs `didslam run` with the library defaults (no config file) on every real
# sequence in a data folder, with each validator, and prints one Markdown
# table row per run: ATE without alignment (m, % of path), after SE(3), the
# Sim(3) scale, RPE over 1 s, the frames tracked ("ok"), and the median
# matches and features per frame. The table of docs/results.md, "Real video".
#   examples/scripts/real_data_table.sh [<didslam> [<data dir> [<validators>]]]
# Defaults: build/examples/tool/didslam, ../shared/data, "hohct jcbb ic none".
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
validators="${3:-hohct jcbb ic none}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

median() { sort -n | awk '{v[NR] = $1} END {if (NR) print v[int((NR + 1) / 2)]; else print "-"}'; }

echo "| sequence | validator | ATE raw | ATE SE(3) | Sim(3) scale | RPE 1 s | frames ok | median matched / features |"
echo "|---|---|---|---|---|---|---|---|"
for seq in "${data}"/*/; do
  seq="${seq%/}"
  name="$(basename "${seq}")"
  [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
  for v in ${validators}; do
    out="${work}/${name}-${v}"
    if ! "${tool}" run --dataset "${seq}" --validator "${v}" --out "${out}" --quiet \
        > "${out}.log" 2>&1; then
      echo "| ${name} | ${v} | run failed: $(tail -n 1 "${out}.log") | | | | | |"
      continue
    fi
    s="${out}/summary.txt"
    raw=$(awk '/^ATE raw/ {gsub(/\(/, "", $5); printf "%.3f m (%s %%)", $3, $5}' "${s}")
    se3=$(awk '/^ATE SE\(3\)/ {printf "%.3f m", $3}' "${s}")
    scale=$(awk '/^ATE Sim\(3\)/ {print $7}' "${s}")
    rpe=$(awk '/^RPE/ {printf "%.3f m, %.2f°", $6, $9}' "${s}")
    csv="${out}/frames.csv"
    ok=$(awk -F, 'NR > 1 {n++; if ($4 == "ok") k++} END {printf "%d / %d", k, n}' "${csv}")
    matched=$(awk -F, 'NR > 2 {print $6}' "${csv}" | median)
    features=$(awk -F, 'NR > 2 {print $8}' "${csv}" | median)
    echo "| ${name} | ${v} | ${raw} | ${se3} | ${scale} | ${rpe} | ${ok} | ${matched} / ${features} |"
  done
done
