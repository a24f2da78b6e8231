#!/usr/bin/env bash
# `didslam run` on the real hand-held checkerboard sequence (README, "Real
# data"), HOHCT, metric start alone: the absolute trajectory error with no
# alignment must stay under 1 % of the path length (issue 5's target).
#
# Why 1 %: on x86-64 the run measures 0.13 % (3.0 mm over 2.38 m) with the
# shipped config; the good band of process noise is narrow (README), so a
# change that loses the track jumps to tens of centimetres — far above the
# bound — while rounding differences stay far below it.
#   run_vamr_test.sh <didslam> <data dir> <config> [<emulator;args>]
# Exit 77 (ctest: skipped) when the data or JPEG decoding is absent.
set -u
tool="$1" data="$2" config="$3"
IFS=';' read -r -a emu <<< "${4:-}"
if [ ! -f "${data}/rgb.txt" ]; then
  echo "SKIP: no real data at ${data} (see the README's 'Real data')"
  exit 77
fi
if ! "${emu[@]}" "${tool}" --help | grep -q '^  eval '; then
  echo "SKIP: this build of didslam has no file port"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
"${emu[@]}" "${tool}" run --dataset "${data}" --config "${config}" --validator hohct \
  --out "${work}" --quiet > "${work}/stdout" 2> "${work}/stderr"
st=$?
cat "${work}/stdout"
if grep -q 'JPEG.*unsupported\|unsupported.*JPEG' "${work}/stderr"; then
  echo "SKIP: this build cannot decode JPEG"; exit 77
fi
if [ "${st}" != 0 ]; then
  echo "FAIL: didslam run exited ${st}"; cat "${work}/stderr"; exit 1
fi
pct=$(awk '/^ATE raw/ {gsub(/\(/, "", $5); print $5}' "${work}/summary.txt")
frames=$(awk '/^frames/ {print $4}' "${work}/summary.txt")
if [ -z "${pct}" ]; then echo "FAIL: no ATE in summary.txt"; exit 1; fi
echo "vamr_checkerboard, HOHCT: ATE raw ${pct} % of path over ${frames} processed frames (bound 1 %)"
[ "${frames}" -ge 700 ] || { echo "FAIL: only ${frames} frames processed"; exit 1; }
awk -v p="${pct}" 'BEGIN { exit !(p < 1.0) }' || { echo "FAIL: ATE ${pct} % >= 1 %"; exit 1; }
echo "PASS"
