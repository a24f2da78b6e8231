#!/usr/bin/env bash
# Lost and found (SPEC §8a), measured: each scenario that breaks tracking on the
# synthetic camera over seeds 1-10 (2 grey levels of noise), and the lens
# covered for 1 s and 5 s in the middle of each real sequence, against the same
# run undisturbed. Prints markdown tables (docs/results.md, "Relocalisation").
#   examples/scripts/relocalisation_table.sh [didslam] [data dir]
# Columns: runs relocalised after the disturbance ended (and within 5 frames of
# it), frames from the end of the disturbance to the relocalisation (median,
# worst), ATE raw over the frames not lost as a multiple of the undisturbed
# run's (median, worst), runs with a false relocalisation (a relocalised frame
# more than 10 cm from the ground truth). ~3 minutes on 2 cores.
set -euo pipefail
tool="${1:-build/examples/tool/didslam}"
data="${2:-../shared/data}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

# Frames from <end> to the first "relocalised" at or after it, or "never".
back_after() { awk -F, -v e="$2" 'NR > 1 && $1 >= e && $4 == "relocalised" {print $1 - e; f = 1; exit}
                                  END {if (!f) print "never"}' "$1"; }
ate() { awk '/^ATE raw/ {print $3}' "$1"; }
# Relocalised frames farther than 0.1 m from the ground truth (same time stamp).
false_relocs() {
  awk -F, 'NR > 1 && $4 == "relocalised" {print $2}' "$1/frames.csv" > "$1/reloc_t"
  awk 'FNR == NR {t[sprintf("%.4f", $1)] = 1; next}
       /^#/ {next} {k = sprintf("%.4f", $1)} k in t {print k, $2, $3, $4}' "$1/reloc_t" "$1/trajectory.tum" > "$1/reloc_est"
  awk 'FNR == NR {e[$1] = $2 " " $3 " " $4; next}
       /^#/ {next} {k = sprintf("%.4f", $1)} k in e {split(e[k], p, " ");
       d = sqrt(($2 - p[1]) ^ 2 + ($3 - p[2]) ^ 2 + ($4 - p[3]) ^ 2); if (d > 0.1) n++} END {print n + 0}' \
      "$1/reloc_est" "$2"
}
stats() { sort -g | awk '{v[NR] = $1} END {if (!NR) {print "- / -"; exit} printf "%s / %s", v[int((NR + 1) / 2)], v[NR]}'; }

echo "| scenario | relocalised (within 5 frames) | frames to relocalise, median / worst | ATE ratio, median / worst | false relocalisations |"
echo "|---|---|---|---|---|"
scenario() {  # <label> <trajectory> <end frame> <switches…>
  local label="$1" traj="$2" end="$3"; shift 3
  local ok=0 fast=0 falses=0
  : > "${work}/frames_to" ; : > "${work}/ratios"
  for seed in 1 2 3 4 5 6 7 8 9 10; do
    local c="${work}/${traj}-${seed}-clean" d="${work}/${traj}-${seed}-run"
    [ -d "${c}" ] || "${tool}" run --quiet --trajectory "${traj}" --noise 2 --seed "${seed}" --out "${c}" > /dev/null 2>&1 &
    "${tool}" run --quiet --trajectory "${traj}" --noise 2 --seed "${seed}" "$@" --out "${d}" > /dev/null 2>&1
    wait
    local b; b=$(back_after "${d}/frames.csv" "${end}")
    if [ "${b}" != never ]; then ok=$((ok + 1)); echo "${b}" >> "${work}/frames_to"; [ "${b}" -le 5 ] && fast=$((fast + 1)); fi
    awk -v a="$(ate "${d}/summary.txt")" -v b="$(ate "${c}/summary.txt")" 'BEGIN {printf "%.2f\n", a / b}' >> "${work}/ratios"
    falses=$((falses + $(false_relocs "${d}" "${d}/groundtruth.tum")))
  done
  echo "| ${label} | ${ok} / 10 (${fast}) | $(stats < "${work}/frames_to") | $(stats < "${work}/ratios") | ${falses} |"
}
scenario "rail, lens covered 1 s (\`--cover 100:15\`)" rail 115 --cover 100:15
scenario "rail, lens covered 5 s (\`--cover 100:75\`)" rail 175 --cover 100:75
scenario "rail, textureless wall 2 s (\`--blank 100:30\`)" rail 130 --blank 100:30
scenario "rail, frozen frames 1 s (\`--freeze 100:15\`)" rail 115 --freeze 100:15
scenario "rail, shake 30° and back after 1 s (\`--shake 100:30:15\`)" rail 115 --shake 100:30:15
scenario "hand-held, lens covered 1 s" handheld 115 --cover 100:15
scenario "hand-held, shake 30° and back after 1 s" handheld 115 --shake 100:30:15

echo
echo "| real sequence | cover | lost frames | relocalised, frames after the image returned | ATE raw, covered / uncovered | false relocalisations |"
echo "|---|---|---|---|---|---|"
for item in "vamr_checkerboard 353 30" "vamr_checkerboard 293 150" "euroc_v1_01 35 20" "euroc_v1_01 25 40" \
            "tum_fr1_rpy 105 30" "tum_fr1_rpy 45 150"; do
  set -- ${item}
  seq="$1" start="$2" frames="$3"
  [ -d "${data}/${seq}" ] || continue
  extra=()
  case "${seq}" in tum_fr1_*) extra=(--readout-s 0.03) ;; esac
  c="${work}/${seq}-clean" d="${work}/${seq}-${start}"
  [ -d "${c}" ] || "${tool}" run --quiet --dataset "${data}/${seq}" "${extra[@]}" --out "${c}" > /dev/null 2>&1
  "${tool}" run --quiet --dataset "${data}/${seq}" "${extra[@]}" --cover "${start}:${frames}" --out "${d}" > /dev/null 2>&1
  end=$((start + frames))
  lost=$(awk -F, 'NR > 1 && $4 == "lost"' "${d}/frames.csv" | wc -l)
  echo "| ${seq} | ${start}:${frames} | ${lost} | $(back_after "${d}/frames.csv" "${end}") | $(ate "${d}/summary.txt") / $(ate "${c}/summary.txt") m | $(false_relocs "${d}" "${data}/${seq}/groundtruth.txt") |"
done
