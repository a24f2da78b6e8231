#!/usr/bin/env bash
# Instructions of each Engine::processFrame on a dataset, under callgrind
# (one dump after each call): the mean, the median and the worst frame, the
# figures of issue 12's cost targets (<= 5 M a frame on average and <= 15 M
# at worst at 752x480). Needs valgrind; a 736-frame sequence takes ~4 min.
#
#   examples/scripts/frame_cost.sh <didslam> <dataset dir> [extra didslam run args]
#
# Prints one line, e.g. "euroc_v1_01: 89 frames, mean 4.54 M, median 4.08 M,
# worst 8.45 M (frame 7)"; frame k is the k-th processed frame after the
# metric start (frame 0).
set -u
. "$(dirname "$0")/per_call_cost.sh"
per_call_cost '*processFrame*' \
  'didslam::Engine<didslam::BasicConfig<float> >::processFrame(didslam::Frame const&)' "$@"
mv "${work}/per_call" "${work}/per_frame"
[ -s "${work}/per_frame" ] || { echo "$0: no per-frame dump (did the function's name change?)" >&2; exit 1; }
awk -v name="$(basename "${seq}")" '{ a[NR] = $2; s += $2; if ($2 > m) { m = $2; at = $1 } }
  END { printf "%s: %d frames, mean %.2f M, median %.2f M, worst %.2f M (frame %d)\n",
               name, NR, s / NR / 1e6, a[int((NR + 1) / 2)] / 1e6, m / 1e6, at }' "${work}/per_frame"
