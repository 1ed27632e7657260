#!/usr/bin/env bash
# Lists the C++ functions longer than a limit (default 60 lines), longest
# first: "<lines> <file>:<first line> <name>". A lambda counts as part of the
# function it is written in. Exit 1 if any is listed, so it can gate a change.
#
#   scripts/long_functions.sh                         # agent/ world/ tools/flocktrack/
#   scripts/long_functions.sh --max 80 common io      # other folders, another limit
set -euo pipefail
cd "$(dirname "$0")/.."

max=60
if [[ "${1:-}" == "--max" ]]; then
  max="$2"
  shift 2
fi
(($# > 0)) || set -- agent world tools/flocktrack

command -v ctags >/dev/null || { echo "long_functions.sh: needs universal-ctags (Debian package universal-ctags)" >&2; exit 2; }

# Universal ctags: function definitions with their first and last line;
# --extras=-{anonymous} leaves lambdas out (they are inside a named function).
listing=$(find "$@" -name '*.cpp' -o -name '*.hpp' | sort |
  xargs ctags --languages=C++ --c++-kinds=f --fields=+ne --extras=-{anonymous} -o - |
  awk -F'\t' -v max="$max" '{
      line = end = 0
      for (i = 4; i <= NF; ++i) {
        if ($i ~ /^line:/) line = substr($i, 6)
        if ($i ~ /^end:/) end = substr($i, 5)
      }
      n = end - line + 1
      if (end > 0 && n > max) printf "%d %s:%d %s\n", n, $2, line, $1
    }' | sort -rn)
if [[ -n "$listing" ]]; then
  echo "$listing"
  echo "long_functions.sh: $(wc -l <<<"$listing") functions longer than $max lines" >&2
  exit 1
fi
echo "long_functions.sh: no function longer than $max lines in $*" >&2
