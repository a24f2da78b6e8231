#!/usr/bin/env bash
# Runs `didslam run` with the library defaults (no config file) on every real
# sequence in a data folder, with each validator, and prints one Markdown
# table row per run: ATE without alignment (m, % of path), after SE(3), the
# Sim(3) scale, RPE over 1 s, the frames tracked ("ok"), the median
# matches and features per frame, the histogram of r (frames with 0, 1, 2
# and 3 or more pairs rejected) and, with DIDSLAM_TABLE_CALLGRIND=1 and
# valgrind installed, the mean instructions per processFrame (callgrind,
# about 10 s a run). The table of docs/results.md, "Real video".
#   examples/scripts/real_data_table.sh [<didslam> [<data dir> [<validators>]]]
# Defaults: build/examples/tool/didslam, ../shared/data, "onepoint hohct jcbb ic none".
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
validators="${3:-onepoint hohct jcbb ic none}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

median() { sort -n | awk '{v[NR] = $1} END {if (NR) print v[int((NR + 1) / 2)]; else print "-"}'; }

callgrind="${DIDSLAM_TABLE_CALLGRIND:-0}"
[ "${callgrind}" = 1 ] && ! command -v valgrind > /dev/null && callgrind=0
echo "| sequence | validator | ATE raw | ATE SE(3) | Sim(3) scale | RPE 1 s | frames ok | median matched / features | r = 0 / 1 / 2 / 3+ | instructions / frame |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for seq in "${data}"/*/; do
  seq="${seq%/}"
  name="$(basename "${seq}")"
  [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
  for v in ${validators}; do
    out="${work}/${name}-${v}"
    if ! "${tool}" run --dataset "${seq}" --validator "${v}" --out "${out}" --quiet \
        > "${out}.log" 2>&1; then
      echo "| ${name} | ${v} | run failed: $(tail -n 1 "${out}.log") | | | | | | | |"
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
    rhist=$(awk -F, 'NR > 2 {r = $7 > 3 ? 3 : $7; h[r]++}
                     END {printf "%d / %d / %d / %d", h[0], h[1], h[2], h[3]}' "${csv}")
    instr="-"
    if [ "${callgrind}" = 1 ]; then
      # Only processFrame is counted (not decoding or output); the init frame
      # is not a processFrame call.
      valgrind --tool=callgrind --toggle-collect='*processFrame*' \
        --callgrind-out-file="${out}.cg" "${tool}" run --dataset "${seq}" --validator "${v}" \
        --out "${out}-cg" --quiet > /dev/null 2>&1
      total=$(awk '/^(summary|totals):/ {print $2; exit}' "${out}.cg")
      frames=$(awk 'END {print NR - 2}' "${csv}")
      instr=$(awk -v t="${total}" -v n="${frames}" 'BEGIN {printf "%.2f M", t / n / 1e6}')
    fi
    echo "| ${name} | ${v} | ${raw} | ${se3} | ${scale} | ${rpe} | ${ok} | ${matched} / ${features} | ${rhist} | ${instr} |"
  done
done
