#!/usr/bin/env bash
# `didslam run` end to end on the built-in synthetic sequence: the files it
# writes, bad usage, and runs stopped by SIGINT and SIGKILL leaving valid
# files of the frames done. Then `didslam eval` on what it wrote, when the
# tool has it.
#   run_command_test.sh <didslam> [<emulator;args>]
set -u
tool="$1"
IFS=';' read -r -a emu <<< "${2:-}"
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
didslam() { "${emu[@]}" "${tool}" "$@"; }

# Every non-comment line of a TUM file has 8 finite numbers; prints the count.
tum_rows() {
  awk '/^#/ {next} NF != 8 {bad = 1} { for (i = 1; i <= NF; ++i) if ($i !~ /^-?[0-9]+(\.[0-9]+)?$/) bad = 1; n++ }
       END { if (bad) print "bad"; else print n + 0 }' "$1"
}

# 1. A short run and its files.
out="${work}/short"
didslam run --max-frames 40 --out "${out}" --quiet > "${work}/short.stdout" 2> "${work}/short.stderr"
st=$?
if [ "${st}" != 0 ]; then
  fail "run --max-frames 40 exited ${st}"; cat "${work}/short.stderr"
fi
[ "$(tum_rows "${out}/trajectory.tum")" = 40 ] || fail "trajectory.tum: $(tum_rows "${out}/trajectory.tum") rows, want 40"
[ "$(tum_rows "${out}/groundtruth.tum")" = 40 ] || fail "groundtruth.tum: $(tum_rows "${out}/groundtruth.tum") rows, want 40"
[ "$(wc -l < "${out}/frames.csv")" = 41 ] || fail "frames.csv: $(wc -l < "${out}/frames.csv") lines, want header + 40"
head -n 1 "${out}/frames.csv" | grep -q '^frame,time_s,status,state,predicted,matched,rejected,features,candidates' ||
  fail "frames.csv header"
awk -F, 'NR > 1 && NF != 26 {exit 1}' "${out}/frames.csv" || fail "frames.csv: a row without 26 fields"
grep -q '^ATE SE(3) ' "${out}/summary.txt" || fail "summary.txt has no ATE"
grep -q '^r histogram' "${work}/short.stdout" || fail "stdout has no r histogram"
head -c 4 "${out}/trajectory.svg" | grep -q '<svg' || fail "trajectory.svg does not start with <svg"
tail -n 1 "${out}/trajectory.svg" | grep -q '</svg>' || fail "trajectory.svg is not closed"
[ "$(head -c 4 "${out}/run.png" | tail -c 3)" = PNG ] || fail "run.png is not a PNG"
didslam plot --run "${out}" --out "${work}/replot.png" > /dev/null || fail "plot --run exited $?"
[ "$(head -c 4 "${work}/replot.png" | tail -c 3)" = PNG ] || fail "plot --run wrote no PNG"
didslam plot > /dev/null 2>&1; st=$?
[ "${st}" = 2 ] || fail "plot without --run exited ${st}, want 2"

# The drone's sweep: its own trajectory, named in the summary.
didslam run --trajectory sweep --max-frames 20 --out "${work}/sweep" --quiet > /dev/null 2>&1 || fail "run --trajectory sweep exited $?"
[ "$(tum_rows "${work}/sweep/groundtruth.tum")" = 20 ] || fail "sweep: groundtruth.tum rows, want 20"
grep -q "synthetic sequence, sweep," "${work}/sweep/summary.txt" || fail "sweep: the summary does not name the sweep"
# The rail stays at z = 0; the sweep flies towards the front wall from its first frame.
awk '!/^#/ && $4 + 0 != 0 { moved = 1 } END { exit !moved }' "${work}/sweep/groundtruth.tum" || fail "sweep: no motion in z, as the rail"
awk '!/^#/ && $4 + 0 != 0 { moved = 1 } END { exit !moved }' "${out}/groundtruth.tum" && fail "the rail moves in z"

# 2. Bad usage: exit 2 and one line naming the reason.
expect_usage_error() {  # <what the message must contain> <args…>
  local want="$1"; shift
  didslam run "$@" > /dev/null 2> "${work}/err"
  local st=$?
  [ "${st}" = 2 ] || fail "run $*: exit ${st}, want 2"
  [ "$(wc -l < "${work}/err")" = 1 ] || fail "run $*: $(wc -l < "${work}/err") lines on stderr, want 1"
  grep -q -- "${want}" "${work}/err" || fail "run $*: stderr '$(cat "${work}/err")' lacks '${want}'"
}
expect_usage_error "--validator" --validator ransac
expect_usage_error "--trajectory takes rail, handheld or sweep" --trajectory drone
expect_usage_error "--bogus" --bogus
expect_usage_error "--max-frames" --max-frames -3
expect_usage_error "--calib, --refs and --readout-s need" --calib x.txt
expect_usage_error "--calib, --refs and --readout-s need" --readout-s 0.03
expect_usage_error "--readout-s takes seconds from 0 to 1" --dataset "${work}" --readout-s 2
expect_usage_error "--moving-object-start" --moving-object-start -1
expect_usage_error "--moving-object-start" --moving-object-start nan
expect_usage_error "--noise" --noise 1e9
expect_usage_error "are for the synthetic sequence" --dataset "${work}" --noise 2
printf 'b_min = 0.05\nno_such_key = 1\n' > "${work}/bad.conf"
expect_usage_error "bad.conf:2: " --config "${work}/bad.conf"
expect_usage_error "missing.conf" --config "${work}/missing.conf"

# 3. Stopped mid-run: wait until some rows are on disk, then signal.
stopped_run() {  # <signal> <dir>
  local sig="$1" dir="$2" pid rows=0 st
  # exec: $! must be the tool itself, not a subshell that would take the
  # signal instead (and, killed, leave the tool running).
  ( exec "${emu[@]}" "${tool}" run --max-frames 3000 --out "${dir}" --quiet > "${dir}.stdout" 2>&1 ) &
  pid=$!
  for _ in $(seq 1 600); do
    rows=$(grep -vc '^#' "${dir}/trajectory.tum" 2> /dev/null)
    [ "${rows:-0}" -ge 20 ] && break
    sleep 0.2
  done
  kill "-${sig}" "${pid}"
  wait "${pid}"
  st=$?
  echo "${st}"
}
st=$(stopped_run INT "${work}/int")
[ "${st}" = 0 ] || fail "SIGINT run exited ${st}, want 0 (a clean stop)"
rows=$(tum_rows "${work}/int/trajectory.tum")
{ [ "${rows}" != bad ] && [ "${rows}" -ge 20 ] && [ "${rows}" -lt 3000 ]; } || fail "SIGINT run: trajectory rows ${rows}"
grep -q 'interrupted' "${work}/int/summary.txt" || fail "SIGINT run: summary.txt does not say interrupted"
st=$(stopped_run KILL "${work}/kill")
[ "${st}" = 137 ] || fail "SIGKILL run exited ${st}, want 137"
rows=$(tum_rows "${work}/kill/trajectory.tum")
{ [ "${rows}" != bad ] && [ "${rows}" -ge 20 ]; } || fail "SIGKILL run: trajectory rows ${rows} (every row must be whole)"
awk -F, 'NR > 1 && NF != 26 {exit 1}' "${work}/kill/frames.csv" || fail "SIGKILL run: a partial frames.csv row"

# 4. didslam eval on the short run (only where the tool has the file port).
if "${emu[@]}" "${tool}" --help | grep -q '^  eval '; then
  didslam eval --gt "${out}/groundtruth.tum" --est "${out}/trajectory.tum" > "${work}/eval.stdout"
  st=$?
  [ "${st}" = 0 ] || fail "eval exited ${st}"
  grep -q '^associated  40 of 40' "${work}/eval.stdout" || fail "eval: $(head -n 1 "${work}/eval.stdout")"
  run_se3=$(awk '/^ATE SE\(3\)/ {print $3}' "${out}/summary.txt")
  eval_se3=$(awk '/^ATE SE\(3\)/ {printf "%.4f", $3}' "${work}/eval.stdout")
  # Printed to 4 decimals from poses that trajectory.tum rounds to 1e-9: a
  # value on a rounding boundary may print one unit apart, no more.
  awk -v a="${run_se3}" -v b="${eval_se3}" 'BEGIN { d = a - b; exit !(d <= 0.00011 && d >= -0.00011) }' ||
    fail "eval ATE SE(3) ${eval_se3} differs from run's ${run_se3}"
  didslam eval --gt "${out}/groundtruth.tum" > /dev/null 2> "${work}/err"
  [ $? = 2 ] || fail "eval without --est: want exit 2"
  echo "1 2 3" > "${work}/broken.tum"
  didslam eval --gt "${work}/broken.tum" --est "${out}/trajectory.tum" > /dev/null 2> "${work}/err"
  [ $? = 2 ] || fail "eval of a broken file: want exit 2"
  grep -q "broken.tum" "${work}/err" || fail "eval of a broken file: '$(cat "${work}/err")' does not name it"
else
  echo "eval: this build has no file port; skipped"
fi

if [ "${failures}" -ne 0 ]; then
  echo "run_command_test: ${failures} failure(s)"
  exit 1
fi
echo "run_command_test: all checks passed"
