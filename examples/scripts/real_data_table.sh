#!/usr/bin/env bash
# Runs `didslam run` with the library defaults (no config file) on every real
# sequence in a data folder, with each validator, and prints one Markdown
# table row per run: ATE without alignment (m, % of path), after SE(3), the
# Sim(3) scale, RPE over 1 s, the frames tracked ("ok"), the median
# matches and features per frame, the histogram of r (frames with 0, 1, 2
# and 3 or more pairs rejected) and, with DIDSLAM_TABLE_CALLGRIND=1 and
# valgrind installed, the mean instructions per processFrame (callgrind,
# about 10 s a run). The table of docs/results.md, "Real video". A sequence
# whose camera has a rolling shutter its calibration file does not give
# (readout_of below) gets one more row, the default validator with that
# readout (--readout-s).
#   examples/scripts/real_data_table.sh [<didslam> [<data dir> [<validators>]]]
# Defaults: build/examples/tool/didslam, ../shared/data, "onepoint hohct jcbb ic none".
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
validators="${3:-onepoint hohct jcbb ic none}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

# Seconds from the first row to the last of rolling-shutter cameras whose
# calibration.txt has no twelfth number: TUM fr1's Kinect, "about 30 ms"
# (shared/data/README.md). The others are global-shutter cameras.
readout_of() { case "$1" in tum_fr1_*) echo 0.03 ;; *) echo "" ;; esac; }

median() { sort -n | awk '{v[NR] = $1} END {if (NR) print v[int((NR + 1) / 2)]; else print "-"}'; }

callgrind="${DIDSLAM_TABLE_CALLGRIND:-0}"
[ "${callgrind}" = 1 ] && ! command -v valgrind > /dev/null && callgrind=0
echo "| sequence | validator | ATE raw | ATE SE(3) | Sim(3) scale | RPE 1 s | frames ok | median matched / features | r = 0 / 1 / 2 / 3+ | instructions / frame |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for seq in "${data}"/*/; do
  seq="${seq%/}"
  name="$(basename "${seq}")"
  [ -f "${seq}/rgb.txt" ] || [ -f "${seq}/mav0/cam0/data.csv" ] || [ -f "${seq}/times.txt" ] || continue
  readout="$(readout_of "${name}")"
  runs="${validators}"
  [ -n "${readout}" ] && runs="${runs} onepoint:${readout}"
  for run in ${runs}; do
    v="${run%%:*}"
    label="${v}"
    extra=()
    if [ "${run}" != "${v}" ]; then
      extra=(--readout-s "${run#*:}")
      label="${v}, readout ${run#*:} s"
    fi
    out="${work}/${name}-${run}"
    if ! "${tool}" run --dataset "${seq}" --validator "${v}" "${extra[@]}" --out "${out}" --quiet \
        > "${out}.log" 2>&1; then
      echo "| ${name} | ${label} | run failed: $(tail -n 1 "${out}.log") | | | | | | | |"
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
        --callgrind-out-file="${out}.cg" "${tool}" run --dataset "${seq}" --validator "${v}" "${extra[@]}" \
        --out "${out}-cg" --quiet > /dev/null 2>&1
      total=$(awk '/^(summary|totals):/ {print $2; exit}' "${out}.cg")
      frames=$(awk 'END {print NR - 2}' "${csv}")
      instr=$(awk -v t="${total}" -v n="${frames}" 'BEGIN {printf "%.2f M", t / n / 1e6}')
    fi
    echo "| ${name} | ${label} | ${raw} | ${se3} | ${scale} | ${rpe} | ${ok} | ${matched} / ${features} | ${rhist} | ${instr} |"
  done
done
