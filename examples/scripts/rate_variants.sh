#!/usr/bin/env bash
# The real sequences at a half and a third of their frame rate: faster motion
# per frame than the folders hold (EuRoC at 10 and 6.7 Hz moves 33-50 mm and
# 1.3-2° a frame, up to 5°), from the same images. Each sequence, then every
# 2nd frame from frame 0 and 1, every 3rd from frame 0, 1 and 2: 18 runs with
# the library defaults (TUM without a readout). A variant that does not start
# at frame 0 gets its reference pixels by projecting the folder's reference
# points with the ground-truth pose of its first frame (pinhole and
# radial-tangential distortion, as calibration.txt gives them); a point that
# falls outside the image is left out.
#
#   examples/scripts/rate_variants.sh <didslam> <data dir> [extra didslam run args]
#
# Prints one row per run (ATE raw in % of path over the frames not lost, the
# tracked fraction, the Sim(3) scale, matches per frame) and how many runs
# are under 3 % of path with 95 % of their frames tracked (docs/results.md,
# "Faster motion"). ~20 s on one core. The variants are folders of symbolic
# links in a temporary directory, removed at the end.
set -u
tool="$1" data="$2"
shift 2
work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT

# make_variant <sequence dir> <out dir> <step> <first>
make_variant() {
  local src="$1" out="$2" step="$3" first="$4"
  mkdir -p "${out}"
  for f in calibration.txt groundtruth.txt images; do ln -s "${src}/${f}" "${out}/${f}"; done
  awk -v k="${step}" -v p="${first}" '/^#/ { print; next } { if (n % k == p) print; n++ }' \
    "${src}/rgb.txt" > "${out}/rgb.txt"
  if [ "${first}" = 0 ]; then
    ln -s "${src}/reference_points.txt" "${out}/reference_points.txt"
    return
  fi
  # The first kept frame's stamp, its ground-truth pose, the calibration,
  # then each reference point projected (T_W_C: p_C = R^T (X - t)).
  local t0
  t0="$(awk '!/^#/ { print $1; exit }' "${out}/rgb.txt")"
  awk -v t0="${t0}" '
    FILENAME ~ /calibration\.txt$/ && !/^#/ && NF >= 11 && !cal { W=$1; H=$2; fx=$3; fy=$4; cx=$5; cy=$6;
      k1=$7; k2=$8; p1=$9; p2=$10; k3=$11; cal=1; next }
    FILENAME ~ /groundtruth\.txt$/ && !/^#/ && sprintf("%.4f", $1) == sprintf("%.4f", t0) {
      tx=$2; ty=$3; tz=$4; x=$5; y=$6; z=$7; w=$8; pose=1; next }
    FILENAME ~ /reference_points\.txt$/ && !/^#/ && NF >= 5 && pose {
      # R from the Hamilton quaternion (x y z w); columns are the camera axes.
      r00=1-2*(y*y+z*z); r01=2*(x*y-z*w); r02=2*(x*z+y*w)
      r10=2*(x*y+z*w); r11=1-2*(x*x+z*z); r12=2*(y*z-x*w)
      r20=2*(x*z-y*w); r21=2*(y*z+x*w); r22=1-2*(x*x+y*y)
      dx=$1-tx; dy=$2-ty; dz=$3-tz
      X=r00*dx+r10*dy+r20*dz; Y=r01*dx+r11*dy+r21*dz; Z=r02*dx+r12*dy+r22*dz
      if (Z <= 0) next
      a=X/Z; b=Y/Z; r2=a*a+b*b; s=1+k1*r2+k2*r2*r2+k3*r2*r2*r2
      xd=a*s+2*p1*a*b+p2*(r2+2*a*a); yd=b*s+p1*(r2+2*b*b)+2*p2*a*b
      u=fx*xd+cx; v=fy*yd+cy
      if (u > 8 && v > 8 && u < W-8 && v < H-8) printf "%s %s %s %.3f %.3f\n", $1, $2, $3, u, v
    }' "${src}/calibration.txt" "${src}/groundtruth.txt" "${src}/reference_points.txt" \
    > "${out}/reference_points.txt"
}

runs=()
for seq in euroc_v1_01 tum_fr1_rpy vamr_checkerboard; do
  src="${data}/${seq}"
  if [ ! -f "${src}/rgb.txt" ]; then echo "skipped ${seq}: not in ${data}"; continue; fi
  runs+=("${src}")
  for v in 2:0 2:1 3:0 3:1 3:2; do
    d="${work}/${seq}-every${v%:*}-from${v#*:}"
    make_variant "$(cd "${src}" && pwd)" "${d}" "${v%:*}" "${v#*:}"
    runs+=("${d}")
  done
done

good=0
printf "%-36s %14s %9s %8s %9s\n" run "ATE raw %path" tracked scale "matches"
for d in "${runs[@]}"; do
  name="$(basename "${d}")"
  out="${work}/out-${name}"
  "${tool}" run --dataset "${d}" --out "${out}" --quiet "$@" > /dev/null 2>&1
  s="${out}/summary.txt"
  pct=$(awk '/^ATE raw/ { gsub(/\(/, "", $5); print $5 }' "${s}" 2>/dev/null)
  trk=$(awk '/^tracked/ { print $2 }' "${s}" 2>/dev/null)
  scale=$(awk '/^ATE Sim\(3\)/ { for (i = 1; i < NF; ++i) if ($i == "scale") print $(i + 1) }' "${s}" 2>/dev/null)
  mpf=$(awk '/^per frame/ { print $3 }' "${s}" 2>/dev/null)
  printf "%-36s %14s %9s %8s %9s\n" "${name}" "${pct:--}" "${trk:-0}" "${scale:--}" "${mpf:--}"
  if [ -n "${pct}" ] && awk -v p="${pct}" -v t="${trk:-0}" 'BEGIN { exit !(p < 3 && t >= 95) }'; then
    good=$((good + 1))
  fi
done
echo "under 3 % of path with >= 95 % of frames tracked: ${good} of ${#runs[@]}"
