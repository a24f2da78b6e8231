#!/usr/bin/env bash
# `didslam run --dataset` on the synthetic sequence written as a TUM folder of
# PGM frames: the same trajectory as the in-memory run (the file port hands
# the engine the same pixels and times), then the same folder with one frame
# truncated, one replaced by a frame of another size and one deleted: each
# is skipped and counted, and the run goes on to the end.
#   run_dataset_test.sh <didslam> <make_synthetic_dataset> [<emulator;args>]
set -u
tool="$1" maker="$2"
IFS=';' read -r -a emu <<< "${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
frames=60

"${emu[@]}" "${maker}" "${work}/seq" "${frames}" || { echo "FAIL: make_synthetic_dataset"; exit 1; }
# The synthetic source has its own parameters (sim/engine_params.hpp); a
# dataset run has the engine defaults, so it is given the same.
printf 'b_min = 0.05\nsigma_px = 0.5\nmax_promotions_per_frame = 2\nsigma_alpha = 2\ntrack.tau_ncc = 0.9\n' > "${work}/b.conf"
"${emu[@]}" "${tool}" run --max-frames "${frames}" --out "${work}/mem" --quiet > "${work}/mem.stdout" 2>&1 ||
  fail "in-memory run: $(tail -n 1 "${work}/mem.stdout")"
"${emu[@]}" "${tool}" run --dataset "${work}/seq" --config "${work}/b.conf" --out "${work}/file" --quiet \
  > "${work}/file.stdout" 2>&1 || fail "dataset run: $(tail -n 1 "${work}/file.stdout")"
cat "${work}/file.stdout"
if ! cmp -s "${work}/mem/trajectory.tum" "${work}/file/trajectory.tum"; then
  fail "the dataset run's trajectory differs from the in-memory run's"
  diff "${work}/mem/trajectory.tum" "${work}/file/trajectory.tum" | head -n 6
fi
grep -q "^ground truth ${frames} poses associated" "${work}/file/summary.txt" ||
  fail "dataset run: ground truth not associated: $(grep '^ground' "${work}/file/summary.txt")"

# Damage: frame 20 truncated, frame 30 of another size, frame 40 missing.
head -c 5000 "${work}/seq/images/000020.pgm" > "${work}/t" && mv "${work}/t" "${work}/seq/images/000020.pgm"
printf 'P5\n10 10\n255\n%0100d' 0 > "${work}/seq/images/000030.pgm"
rm "${work}/seq/images/000040.pgm"
"${emu[@]}" "${tool}" run --dataset "${work}/seq" --config "${work}/b.conf" --out "${work}/bad" \
  > "${work}/bad.stdout" 2> "${work}/bad.stderr"
st=$?
[ "${st}" = 0 ] || fail "damaged dataset run exited ${st}: $(tail -n 2 "${work}/bad.stderr")"
grep -q "^frames      ${frames} acquired, 56 processed, 0 refused by the engine, 3 bad frames skipped" \
  "${work}/bad/summary.txt" || fail "damaged run: $(grep '^frames' "${work}/bad/summary.txt")"
for n in 000020 000030 000040; do
  grep -q "${n}.pgm" "${work}/bad.stderr" || fail "no message names ${n}.pgm"
done
[ "$(grep -c ',bad data,' "${work}/bad/frames.csv")" = 3 ] || fail "frames.csv: not 3 'bad data' rows"

if [ "${failures}" -ne 0 ]; then
  echo "run_dataset_test: ${failures} failure(s)"
  exit 1
fi
echo "run_dataset_test: all checks passed"
