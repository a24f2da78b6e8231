#!/usr/bin/env bash
# `didslam run` on one real sequence of ../shared/data (docs/results.md, "Real
# video") with the library defaults (no config file, no --validator), metric
# start alone: the absolute trajectory error with no alignment must stay under
# the bound, in % of the path length, over at least <min frames> processed.
#   run_real_sequence_test.sh <didslam> <data dir> <bound %> <min frames> [<emulator;args>]
#
# The bounds (tests/tool/CMakeLists.txt) sit between what the defaults measure
# and what a lost track gives, so rounding differences pass and a regression
# fails. Exit 77 (ctest: skipped) when the data or an image decoder is absent.
set -u
tool="$1" data="$2" bound="$3" min_frames="$4"
IFS=';' read -r -a emu <<< "${5:-}"
name="$(basename "${data}")"
if [ ! -f "${data}/rgb.txt" ] && [ ! -d "${data}/images" ]; then
  echo "SKIP: no real data at ${data} (see docs/results.md, 'Real video')"
  exit 77
fi
if ! "${emu[@]}" "${tool}" --help | grep -q '^  eval '; then
  echo "SKIP: this build of didslam has no file port"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
"${emu[@]}" "${tool}" run --dataset "${data}" --out "${work}" --quiet \
  > "${work}/stdout" 2> "${work}/stderr"
st=$?
cat "${work}/stdout"
if grep -qi 'unsupported' "${work}/stderr"; then
  echo "SKIP: this build cannot decode the sequence's images"; cat "${work}/stderr"; exit 77
fi
if [ "${st}" != 0 ]; then
  echo "FAIL: didslam run exited ${st}"; cat "${work}/stderr"; exit 1
fi
pct=$(awk '/^ATE raw/ {gsub(/\(/, "", $5); print $5}' "${work}/summary.txt")
frames=$(awk '/^frames/ {print $4}' "${work}/summary.txt")
validator=$(awk '/^validator/ {print $2}' "${work}/summary.txt")
if [ -z "${pct}" ]; then echo "FAIL: no ATE in summary.txt"; exit 1; fi
echo "${name}, defaults (${validator}): ATE raw ${pct} % of path over ${frames} processed frames (bound ${bound} %)"
[ "${frames}" -ge "${min_frames}" ] || { echo "FAIL: only ${frames} frames processed"; exit 1; }
awk -v p="${pct}" -v b="${bound}" 'BEGIN { exit !(p < b) }' || { echo "FAIL: ATE ${pct} % >= ${bound} %"; exit 1; }
echo "PASS"
