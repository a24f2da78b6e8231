# Sourced by frame_cost.sh and reloc_cost.sh: runs `didslam run --dataset`
# under callgrind, collecting inside one function and dumping after each of
# its calls, and leaves "<dump number> <instructions>" per call, sorted by
# instructions, in ${work}/per_call.
#   per_call_cost <toggle-collect pattern> <dump-after signature> "$@"
# where "$@" is the calling script's own arguments: <didslam> <dataset dir> [extra run args].
set -u
per_call_cost() {
  local toggle="$1" dump_after="$2"
  shift 2
  if [ $# -lt 2 ]; then
    echo "usage: $0 <didslam> <dataset dir> [extra didslam run args]" >&2
    exit 2
  fi
  local tool="$1"
  seq="$2"
  shift 2
  command -v valgrind > /dev/null || { echo "$0: valgrind is not installed" >&2; exit 2; }
  work="$(mktemp -d)"
  trap 'rm -rf "${work}"' EXIT
  valgrind --tool=callgrind --dump-instr=no "--toggle-collect=${toggle}" "--dump-after=${dump_after}" \
    --callgrind-out-file="${work}/cg" "${tool}" run --dataset "${seq}" --quiet --out "${work}/out" "$@" \
    > "${work}/log" 2>&1 || { echo "$0: the run failed: $(tail -n 1 "${work}/log")" >&2; exit 1; }
  local f
  shopt -s nullglob  # no dump (no call): an empty list
  for f in "${work}"/cg.*; do
    echo "${f##*.} $(awk '/^totals:/ {print $2}' "${f}")"
  done | sort -k2 -n > "${work}/per_call"
}
