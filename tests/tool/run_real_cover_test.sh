#!/usr/bin/env bash
# The lens covered in the middle of a real sequence (SPEC §8a; docs/results.md,
# "Relocalisation"), library defaults: the covered frames are never tracked
# "ok", the engine says "lost" while covered, trajectory.tum leaves out every
# lost frame (one "# lost" line each), and the run's ATE over the frames not
# lost stays under <ratio> times the uncovered run's (a relocalisation from a
# wrong pose would blow it up). With <want> = relocalised the engine must also
# be relocalised within <within> frames of the image returning; with any, the
# frame it came back (or not) is printed, not asserted (EuRoC and TUM do not
# come back yet: docs/results.md).
#   run_real_cover_test.sh <didslam> <data dir> <start> <frames> <ratio> <want> <within>
# Exit 77 (ctest: skipped) when the data or an image decoder is absent.
set -u
tool="$1" data="$2" start="$3" frames="$4" ratio="$5" want="$6" within="$7"
name="$(basename "${data}")"
if [ ! -f "${data}/rgb.txt" ] && [ ! -d "${data}/images" ] && [ ! -d "${data}/mav0" ]; then
  echo "SKIP: no real data at ${data} (see docs/results.md, 'Real video')"
  exit 77
fi
if ! "${tool}" --help | grep -q '^  eval '; then
  echo "SKIP: this build of didslam has no file port"
  exit 77
fi
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
extra=()
case "${name}" in tum_fr1_*) extra=(--readout-s 0.03) ;; esac
for run in clean covered; do
  cover=()
  [ "${run}" = covered ] && cover=(--cover "${start}:${frames}")
  "${tool}" run --dataset "${data}" "${extra[@]}" "${cover[@]}" --out "${work}/${run}" --quiet \
    > "${work}/${run}.stdout" 2> "${work}/${run}.stderr"
  st=$?
  if grep -qi 'unsupported' "${work}/${run}.stderr"; then
    echo "SKIP: this build cannot decode the sequence's images"; exit 77
  fi
  [ "${st}" = 0 ] || { echo "FAIL: ${run} run exited ${st}: $(tail -n 1 "${work}/${run}.stderr")"; exit 1; }
done
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
csv="${work}/covered/frames.csv"
last=$((start + frames - 1))
states() { awk -F, -v a="$1" -v b="$2" 'NR > 1 && $1 >= a && $1 <= b {print $4}' "${csv}"; }
states "${start}" "${last}" | grep -qx ok && fail "a covered frame is tracked ok"
states "${start}" "${last}" | grep -qx lost || fail "no covered frame is reported lost"
lost=$(awk -F, 'NR > 1 && ($4 == "lost" || $4 == "reset")' "${csv}" | wc -l)
[ "$(grep -c '^# lost ' "${work}/covered/trajectory.tum")" = "${lost}" ] ||
  fail "trajectory.tum marks $(grep -c '^# lost ' "${work}/covered/trajectory.tum") lost frames, frames.csv ${lost}"
back=$(awk -F, -v a="$((last + 1))" 'NR > 1 && $1 >= a && $4 == "relocalised" {print $1; exit}' "${csv}")
ate() { awk '/^ATE raw/ {print $3}' "$1/summary.txt"; }
clean=$(ate "${work}/clean") covered=$(ate "${work}/covered")
echo "${name}, cover ${start}:${frames}: ATE raw ${covered} m over the frames not lost (uncovered ${clean} m," \
     "bound ${ratio}x); ${lost} frames lost; relocalised at frame ${back:-never} (the image returned at $((last + 1)))"
awk -v c="${covered}" -v u="${clean}" -v r="${ratio}" 'BEGIN { exit !(c <= r * u) }' ||
  fail "ATE ${covered} m > ${ratio} x ${clean} m"
if [ "${want}" = relocalised ]; then
  [ -n "${back}" ] && [ "${back}" -le $((last + within)) ] ||
    fail "not relocalised within ${within} frames of the image returning (frame ${back:-never})"
fi
[ "${failures}" = 0 ] || exit 1
echo "PASS"
