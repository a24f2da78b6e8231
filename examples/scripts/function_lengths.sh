#!/usr/bin/env bash
# Lists the longest functions under the given folders (default examples/),
# in lines from the line of the function's name to its closing brace, by
# Universal Ctags (lambdas are counted inside the function that holds them).
#   examples/scripts/function_lengths.sh [--max N] [--top K] [DIR...]
# --max N: exit 1 if any function is longer than N lines.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
max=0
top=15
dirs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --max) max="$2"; shift 2 ;;
    --top) top="$2"; shift 2 ;;
    *) dirs+=("$1"); shift ;;
  esac
done
[ ${#dirs[@]} -gt 0 ] || dirs=(examples)
command -v ctags > /dev/null || { echo "function_lengths.sh: needs Universal Ctags" >&2; exit 2; }
command -v python3 > /dev/null || { echo "function_lengths.sh: needs python3" >&2; exit 2; }
table=$(find "${dirs[@]}" \( -name '*.cpp' -o -name '*.hpp' \) -print0 |
  xargs -0 ctags --languages=C++ --kinds-C++=f --fields=+ne --output-format=json -o - |
  python3 -c '
import json, sys
for line in sys.stdin:
    t = json.loads(line)
    if t.get("kind") != "function" or t["name"].startswith("__anon") or "end" not in t:
        continue
    scope = "::".join(s for s in t.get("scope", "").split("::") if not s.startswith("__anon"))
    name = (scope + "::" if scope else "") + t["name"]
    print("%d\t%s:%d\t%s" % (t["end"] - t["line"] + 1, t["path"], t["line"], name))
' | sort -k1,1nr)
printf 'lines\twhere\tfunction\n'
# awk reads the whole table: head would close the pipe early and, under
# pipefail, fail the script by SIGPIPE whenever printf had not finished.
printf '%s\n' "${table}" | awk -v k="${top}" 'NR <= k'
if [ "${max}" -gt 0 ]; then
  over=$(printf '%s\n' "${table}" | awk -F'\t' -v m="${max}" '$1 > m' | wc -l)
  if [ "${over}" -gt 0 ]; then
    echo "function_lengths.sh: ${over} function(s) over ${max} lines" >&2
    exit 1
  fi
fi
