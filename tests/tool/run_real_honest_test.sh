#!/usr/bin/env bash
# `didslam run` on one real sequence of ../shared/data with the library
# defaults: no pose reported as tracked may be wrong by more than a bound —
# where the estimate cannot be kept the engine must say "lost" (written
# "# lost t" in trajectory.tum), never carry on with a silent wrong pose
# (issue "Real video", "Bad input"). Each pose of trajectory.tum that is not
# a lost line is compared, with no alignment, to the ground truth at its time
# stamp (the datasets' groundtruth.txt holds a pose at every image stamp).
#   run_real_honest_test.sh <didslam> <data dir> <max error m> [<readout s>]
# Exit 77 (ctest: skipped) when the data or an image decoder is absent.
set -u
tool="$1" data="$2" bound="$3" readout="${4:-}"
name="$(basename "${data}")"
if [ ! -f "${data}/rgb.txt" ] || [ ! -f "${data}/groundtruth.txt" ]; then
  echo "SKIP: no real data at ${data} (see docs/results.md, 'Real video')"
  exit 77
fi
if ! "${tool}" --help | grep -q '^  eval '; then
  echo "SKIP: this build of didslam has no file port"
  exit 77
fi
extra=()
[ -n "${readout}" ] && extra=(--readout-s "${readout}")
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
"${tool}" run --dataset "${data}" "${extra[@]}" --out "${work}" --quiet \
  > "${work}/stdout" 2> "${work}/stderr"
st=$?
if grep -qi 'unsupported' "${work}/stderr"; then
  echo "SKIP: this build cannot decode the sequence's images"; cat "${work}/stderr"; exit 77
fi
if [ "${st}" != 0 ]; then
  echo "FAIL: didslam run exited ${st}"; cat "${work}/stderr"; exit 1
fi
# Both files carry the image stamps: matched to 0.1 ms, and every pose
# written must have its ground truth.
awk -v bound="${bound}" '
  function key(t) { return sprintf("%.4f", t) }
  FNR == NR { if ($0 !~ /^#/ && NF >= 4) { gx[key($1)] = $2; gy[key($1)] = $3; gz[key($1)] = $4 }; next }
  /^#/ || NF < 4 { next }
  {
    k = key($1)
    if (!(k in gx)) { missing++; next }
    e = sqrt(($2 - gx[k])^2 + ($3 - gy[k])^2 + ($4 - gz[k])^2)
    n++
    if (e > worst) { worst = e; at = $1 }
  }
  END {
    printf "%d poses reported tracked (%d without ground truth), largest error %.4f m at t = %s (bound %s m)\n", n, missing, worst, at, bound
    if (n < 10) { print "FAIL: fewer than 10 poses reported tracked"; exit 1 }
    if (missing > 0) { print "FAIL: poses without ground truth at their time stamp"; exit 1 }
    if (worst > bound) { print "FAIL: a pose reported tracked is wrong by more than the bound"; exit 1 }
    print "PASS"
  }' "${data}/groundtruth.txt" "${work}/trajectory.tum"
