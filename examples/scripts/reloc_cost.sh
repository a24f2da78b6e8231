#!/usr/bin/env bash
# Instructions of each relocalisation attempt (didslam::relocalise, one per
# lost frame) on a dataset, under callgrind (one dump after each call): the
# mean, the median and the worst attempt, the figures of the "Lost and
# found" issue's cost target (<= 20 M a frame). Needs valgrind. Pass a loss,
# e.g. --cover 200:40 (the checkerboard's 20 attempts take ~10 s).
#
#   examples/scripts/reloc_cost.sh <didslam> <dataset dir> [extra didslam run args]
#
# Prints one line, e.g. "vamr_checkerboard: 20 attempts, mean 17.68 M,
# median 16.98 M, worst 22.23 M".
set -u
. "$(dirname "$0")/per_call_cost.sh"
per_call_cost 'didslam::Status didslam::relocalise<*' \
  'didslam::Status didslam::relocalise<didslam::BasicConfig<float> >(didslam::CameraModel<didslam::BasicConfig<float>::Scalar> const&, didslam::CornerDetectorParams const&, didslam::RelocalisationMap<didslam::BasicConfig<float> > const&, didslam::GreyImageView const&, didslam::Pose<didslam::BasicConfig<float>::Scalar> const&, didslam::RelocalisationParams<didslam::BasicConfig<float>::Scalar> const&, unsigned int, void*, unsigned long, didslam::RelocalisationResult<didslam::BasicConfig<float>::Scalar>*)' \
  "$@"
cut -d' ' -f2 "${work}/per_call" > "${work}/per_attempt"
[ -s "${work}/per_attempt" ] ||
  { echo "$0: no attempt dumped (no lost frame, or the function's name changed)" >&2; exit 1; }
awk -v name="$(basename "${seq}")" '{ a[NR] = $1; s += $1 }
  END { printf "%s: %d attempts, mean %.2f M, median %.2f M, worst %.2f M\n",
               name, NR, s / NR / 1e6, a[int((NR + 1) / 2)] / 1e6, a[NR] / 1e6 }' "${work}/per_attempt"
