#!/usr/bin/env bash
# `didslam run` on the real hand-held checkerboard sequence (docs/results.md, "Real
# video") with the library defaults (no config file), HOHCT, metric start
# alone: the absolute trajectory error with no alignment must stay under 1 %
# of the path length (the real-video issue's target).
#
# Why 1 %: on x86-64 the run measures 0.51 % (12.1 mm over 2.38 m); a change
# that loses the track jumps to tens of centimetres (34.7 % with the former
# defaults) — far above the bound — while rounding differences stay below it.
#   run_vamr_test.sh <didslam> <data dir> [<emulator;args>]
# Exit 77 (ctest: skipped) when the data or JPEG decoding is absent.
set -u
tool="$1" data="$2"
IFS=';' read -r -a emu <<< "${3:-}"
if [ ! -f "${data}/rgb.txt" ]; then
  echo "SKIP: no real data at ${data} (see docs/results.md, 'Real video')"
  exit 77
fi
if ! "${emu[@]}" "${tool}" --help | grep -q '^  eval '; then
  echo "SKIP: this build of didslam has no file port"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
"${emu[@]}" "${tool}" run --dataset "${data}" --validator hohct \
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
