#!/usr/bin/env bash
# The real sequences played forwards and backwards: frames 0..N-1, N-2..0,
# 1..N-1, ... for LEGS legs, with new time stamps at the sequence's median
# frame spacing and each frame's ground truth carried along. EuRoC's 90
# frames become 357 (4 legs) or 535 (6): a long run in which the map is
# replaced many times over, so the metric scale must be carried from one
# generation of DI-D features to the next (the drone sequences didslam is
# measured on are 300-460 frames of back-and-forth flight). The motion
# reverses within one frame at each end (a velocity step of twice the
# speed): a harder turn than a real drone's.
#
#   examples/scripts/back_and_forth.sh <didslam> <data dir> [legs] [extra didslam run args]
#
# Prints one row per sequence: frames, ATE raw in % of path over the frames
# not lost, the tracked fraction, ATE after Sim(3) and its scale, matches per
# frame. legs defaults to 4. The folders are built in a temporary directory
# (rgb.txt names the original images, groundtruth.txt is rewritten with the
# new stamps) and removed at the end.
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 <didslam> <data dir> [legs] [extra didslam run args]" >&2
  exit 2
fi
tool="$1" data="$2"
shift 2
legs=4
if [ $# -gt 0 ] && [[ "$1" =~ ^[0-9]+$ ]]; then
  legs="$1"
  shift
fi
if [ "${legs}" -lt 1 ]; then
  echo "legs must be at least 1" >&2
  exit 2
fi
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

# make_back_and_forth <sequence dir> <out dir> <legs>
make_back_and_forth() {
  local src="$1" out="$2" n_legs="$3"
  mkdir -p "${out}"
  for f in calibration.txt reference_points.txt; do ln -s "${src}/${f}" "${out}/${f}"; done
  # awk reads the ground truth (keyed by its stamp to 1 ms), then the frames;
  # its END writes the legs.
  awk -v src="${src}" -v legs="${n_legs}" -v out="${out}" '
    BEGIN { n = 0 }
    FILENAME ~ /groundtruth\.txt$/ {
      if (!/^#/ && NF >= 8) { pose = $0; sub(/^[ \t]*[^ \t]+[ \t]+/, "", pose); gt[sprintf("%.3f", $1)] = pose }
      next
    }
    !/^#/ && NF >= 2 { t[n] = $1; img[n] = $2; n++ }
    END {
      if (n < 2) exit 1
      for (i = 1; i < n; i++) d[i] = t[i] - t[i - 1]
      m = n - 1; for (i = 1; i < n; i++) s[i] = d[i]
      for (i = 1; i < n; i++) for (j = i + 1; j < n; j++) if (s[j] < s[i]) { x = s[i]; s[i] = s[j]; s[j] = x }
      dt = s[1 + int(m / 2)]
      k = 0
      for (leg = 0; leg < legs; leg++) {
        if (leg == 0) { a = 0; b = n - 1; step = 1 }
        else if (leg % 2) { a = n - 2; b = 0; step = -1 }
        else { a = 1; b = n - 1; step = 1 }
        for (i = a; step > 0 ? i <= b : i >= b; i += step) {
          stamp = sprintf("%.6f", t[0] + k * dt); k++
          printf "%s %s/%s\n", stamp, src, img[i] > (out "/rgb.txt")
          key = sprintf("%.3f", t[i])
          if (key in gt) printf "%s %s\n", stamp, gt[key] > (out "/groundtruth.txt")
        }
      }
    }' "${src}/groundtruth.txt" "${src}/rgb.txt"
}

printf "%-30s %7s %14s %9s %12s %8s %9s\n" run frames "ATE raw %path" tracked "Sim(3) m" scale matches
for seq in euroc_v1_01 tum_fr1_rpy vamr_checkerboard; do
  src="${data}/${seq}"
  if [ ! -f "${src}/rgb.txt" ]; then echo "skipped ${seq}: not in ${data}"; continue; fi
  d="${work}/${seq}-x${legs}"
  if ! make_back_and_forth "$(cd "${src}" && pwd)" "${d}" "${legs}"; then
    echo "skipped ${seq}: no frames"
    continue
  fi
  out="${work}/out-${seq}"
  "${tool}" run --dataset "${d}" --out "${out}" --quiet "$@" > /dev/null 2>&1
  s="${out}/summary.txt"
  awk -v name="$(basename "${d}")" -v frames="$(grep -vc '^#' "${d}/rgb.txt")" '
    /^ATE raw/ { gsub(/\(/, "", $5); pct = $5 }
    /^tracked/ { tracked = $2 }
    /^ATE Sim/ { sim = $3; scale = $7 }
    /^per frame/ { matches = $3 }
    END { printf "%-30s %7s %14s %9s %12s %8s %9s\n", name, frames, pct == "" ? "-" : pct,
          tracked == "" ? "-" : tracked, sim == "" ? "-" : sim, scale == "" ? "-" : scale,
          matches == "" ? "-" : matches }' "${s}" 2>/dev/null || echo "$(basename "${d}"): no summary"
done
