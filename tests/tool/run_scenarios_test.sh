#!/usr/bin/env bash
# `didslam run` under the scenarios that break tracking (--cover, --freeze,
# --blank, --shake): bad values are usage errors; on the synthetic rail each
# completes, its summary says what was applied on which frames, the
# disturbed frames are not tracked "ok", the engine is relocalised within 5
# frames of a cover, a blank wall or a freeze ending (SPEC §8a; the summary lists the
# loss and the relocalisation, trajectory.tum leaves the lost frames out),
# and a shake's jump is in the ground truth. With the dataset maker, --cover
# on a dataset.
#   run_scenarios_test.sh <didslam> [<make_synthetic_dataset>] [<emulator;args>]
set -u
tool="$1" maker="${2:-}"
IFS=';' read -r -a emu <<< "${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
didslam() { "${emu[@]}" "${tool}" "$@"; }

# 1. Bad values: exit 2 and one line naming the reason.
expect_usage_error() {  # <what the message must contain> <args…>
  local want="$1"; shift
  didslam run "$@" > /dev/null 2> "${work}/err"
  local st=$?
  [ "${st}" = 2 ] || fail "run $*: exit ${st}, want 2"
  [ "$(wc -l < "${work}/err")" = 1 ] || fail "run $*: $(wc -l < "${work}/err") lines on stderr, want 1"
  grep -q -- "${want}" "${work}/err" || fail "run $*: stderr '$(cat "${work}/err")' lacks '${want}'"
}
expect_usage_error "--cover takes START:FRAMES" --cover 0:5
expect_usage_error "--cover takes START:FRAMES" --cover 10
expect_usage_error "--cover takes START:FRAMES" --cover 10:-2
expect_usage_error "--freeze takes START:FRAMES" --freeze 10:5:1
expect_usage_error "--blank takes START:FRAMES" --blank x:5
expect_usage_error "--freeze 110:3 overlaps --cover 100:15" --cover 100:15 --freeze 110:3
expect_usage_error "--shake takes FRAME:DEGREES" --shake 10:200
expect_usage_error "--shake takes FRAME:DEGREES" --shake 10
expect_usage_error "--shake takes FRAME:DEGREES" --shake 0:30
expect_usage_error "--shake at frame 10 overlaps --cover 12:3" --dataset "${work}" --cover 12:3 --shake 10:30
didslam run --help | grep -q -- '--cover START:FRAMES' || fail "run --help does not list --cover"
didslam run --help | grep -q -- '--shake FRAME:DEGREES' || fail "run --help does not list --shake"

# States of frames [first, last] of a frames.csv, one word a frame.
states() { awk -F, -v a="$2" -v b="$3" 'NR > 1 && $1 >= a && $1 <= b {print $4}' "$1"; }

# 2. Each frame scenario on the synthetic rail: it completes, the summary
# names its frames, the frames before are tracked "ok" and, unless the last
# argument is "any", none of the disturbed frames is.
scenario_run() {  # <name> <switch> <start> <frames> <summary text> [any]
  local name="$1" switch="$2" start="$3" frames="$4" what="$5" out="${work}/$1" last
  last=$(($3 + $4 - 1))
  didslam run "${switch}" "${start}:${frames}" --max-frames 200 --out "${out}" --quiet \
    > "${out}.stdout" 2> "${out}.stderr" || { fail "${name}: exit $?: $(tail -n 1 "${out}.stderr")"; return; }
  grep -q "^scenario    ${name} frames ${start}-${last} (${what}): ${frames} of ${frames} applied" \
    "${out}/summary.txt" || fail "${name}: summary: $(grep '^scenario' "${out}/summary.txt")"
  [ "$(states "${out}/frames.csv" "${start}" "${last}" | wc -l)" = "${frames}" ] ||
    fail "${name}: frames.csv lacks frames ${start}-${last}"
  [ "${6:-}" != any ] && states "${out}/frames.csv" "${start}" "${last}" | grep -qx ok &&
    fail "${name}: a disturbed frame is tracked ok: $(states "${out}/frames.csv" "${start}" "${last}" | tr '\n' ' ')"
  [ "$(states "${out}/frames.csv" 1 $((start - 1)) | grep -cvx ok)" = 0 ] ||
    fail "${name}: frames before ${start} not all ok"
  echo "${name} ${start}:${frames}: states: $(states "${out}/frames.csv" "${start}" "${last}" | uniq -c | tr -s ' \n' ' ')"
  echo "${name} ${start}:${frames}: states after: $(states "${out}/frames.csv" "$((last + 1))" "$((last + 30))" | uniq -c | tr -s ' \n' ' ')"
  grep '^ATE SE(3)' "${out}/summary.txt"
}
scenario_run cover --cover 100 15 "black, every pixel 0"
scenario_run blank --blank 100 15 "uniform grey 128"
# A frozen image (the same pixels again) is detected: no frame of it "ok".
scenario_run freeze --freeze 100 15 "the last good image repeated"
# Relocalised within 5 frames of the image returning; lost frames are
# comments in trajectory.tum and listed in the summary.
for name in cover blank freeze; do
  out="${work}/${name}"
  states "${out}/frames.csv" 115 119 | grep -qx relocalised ||
    fail "${name}: not relocalised in frames 115-119: $(states "${out}/frames.csv" 115 119 | tr '\n' ' ')"
  lost=$(states "${out}/frames.csv" 1 199 | grep -cxE 'lost|reset')
  [ "${lost}" -gt 0 ] || fail "${name}: no frame lost"
  [ "$(grep -c '^# lost ' "${out}/trajectory.tum")" = "${lost}" ] ||
    fail "${name}: trajectory.tum marks $(grep -c '^# lost ' "${out}/trajectory.tum") lost frames, frames.csv ${lost}"
  grep -q '^relocalised frame 11[5-9] ' "${out}/summary.txt" ||
    fail "${name}: summary: $(grep -E '^(lost|relocalised)' "${out}/summary.txt" | tr '\n' ' ')"
done

# 3. A shake of 30 degrees at frame 100, back after 5 frames: the run
# completes and the ground truth turns by 30 degrees between frames 99 and
# 100 (and back between 104 and 105), by well under a degree elsewhere.
out="${work}/shake"
didslam run --shake 100:30:5 --max-frames 150 --out "${out}" --quiet > "${out}.stdout" 2> "${out}.stderr" ||
  fail "shake: exit $?: $(tail -n 1 "${out}.stderr")"
grep -q '^scenario    shake at frame 100: a pan of +30.0 deg about the camera.s y axis, turned back at frame 105' \
  "${out}/summary.txt" || fail "shake: summary: $(grep '^scenario' "${out}/summary.txt")"
# The turn between consecutive ground-truth rows, degrees: 2 acos |q1 . q2|.
awk '/^#/ {next} { if (n > 0) { d = qx * $5 + qy * $6 + qz * $7 + qw * $8; if (d < 0) d = -d; if (d > 1) d = 1;
       printf "%d %.3f\n", n, 2 * atan2(sqrt(1 - d * d), d) * 57.29577951308232 }
       qx = $5; qy = $6; qz = $7; qw = $8; n++ }' "${out}/groundtruth.tum" > "${work}/turns"
awk '$1 == 100 || $1 == 105 { if ($2 < 29.9 || $2 > 30.1) bad = 1; next } $2 > 1 { bad = 1 } END { exit bad }' \
  "${work}/turns" || fail "shake: ground-truth turns: $(awk '$2 > 1' "${work}/turns" | tr '\n' ' ')"
echo "shake 100:30:5: states 100-130: $(states "${out}/frames.csv" 100 130 | uniq -c | tr -s ' \n' ' ')"

# 4. Any dataset: --cover, and --shake as a warp, on the synthetic sequence
# written as a TUM folder.
if [ -n "${maker}" ]; then
  "${emu[@]}" "${maker}" "${work}/seq" 60 || fail "make_synthetic_dataset"
  didslam run --dataset "${work}/seq" --cover 20:5 --out "${work}/ds" --quiet > "${work}/ds.stdout" 2>&1 ||
    fail "dataset cover: $(tail -n 1 "${work}/ds.stdout")"
  grep -q '^scenario    cover frames 20-24 (black, every pixel 0): 5 of 5 applied' "${work}/ds/summary.txt" ||
    fail "dataset cover: summary: $(grep '^scenario' "${work}/ds/summary.txt")"
  states "${work}/ds/frames.csv" 20 24 | grep -qx ok && fail "dataset cover: a covered frame is tracked ok"
  # Every frame not lost or reset (the metric start included) has its ground truth.
  tracked=$((60 - $(states "${work}/ds/frames.csv" 1 59 | grep -cxE 'lost|reset')))
  grep -q "^ground truth ${tracked} poses associated" "${work}/ds/summary.txt" ||
    fail "dataset cover: ground truth not associated for the ${tracked} frames not lost: $(grep '^ground' "${work}/ds/summary.txt")"
  didslam run --dataset "${work}/seq" --shake 20:30:3 --out "${work}/dsw" --quiet > "${work}/dsw.stdout" 2>&1 ||
    fail "dataset shake: $(tail -n 1 "${work}/dsw.stdout")"
  grep -q '^scenario    shake frames 20-22 (warped as a pan of +30.0 deg, distortion ignored): 3 of 3 applied' \
    "${work}/dsw/summary.txt" || fail "dataset shake: summary: $(grep '^scenario' "${work}/dsw/summary.txt")"
fi

if [ "${failures}" -ne 0 ]; then
  echo "run_scenarios_test: ${failures} failure(s)"
  exit 1
fi
echo "run_scenarios_test: all checks passed"
