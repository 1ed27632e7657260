#!/usr/bin/env bash
# Style and static checks (not part of .ci/run):
#   clang-format 14 --dry-run with .clang-format: the lines it would change;
#   clang-tidy 14 with .clang-tidy over a build's compile_commands.json.
#
#   scripts/lint.sh                      # every first-party C++ file
#   scripts/lint.sh tools/flocktrack/*.cpp world/src/realtime_world.cpp
#   scripts/lint.sh --format-only        # fast: no compile database needed
#   scripts/lint.sh --build build-debug  # another build folder (default: build)
# Exit 0 when both are clean, 1 when either reported something, 2 on bad use.
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
format=1
tidy=1
files=()
while (($# > 0)); do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --format-only) tidy=0; shift ;;
    --tidy-only) format=0; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    -*) echo "lint.sh: unknown option $1" >&2; exit 2 ;;
    *) files+=("$1"); shift ;;
  esac
done
if ((${#files[@]} == 0)); then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' | grep -Ev '^(build|out)/')
fi

clang_format=$(command -v clang-format-14 || command -v clang-format || true)
clang_tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
status=0

if ((format)); then
  [[ -n "$clang_format" ]] || { echo "lint.sh: clang-format not found (Debian package clang-format-14)" >&2; exit 2; }
  changed=0
  for f in "${files[@]}"; do
    n=$("$clang_format" --style=file "$f" | diff "$f" - | grep -c '^>' || true)
    if ((n > 0)); then
      echo "clang-format: $f: $n lines would change"
      changed=$((changed + n))
    fi
  done
  echo "clang-format: $changed lines would change in ${#files[@]} files" >&2
  ((changed == 0)) || status=1
fi

if ((tidy)); then
  [[ -n "$clang_tidy" ]] || { echo "lint.sh: clang-tidy not found (Debian package clang-tidy-14)" >&2; exit 2; }
  [[ -f "$build/compile_commands.json" ]] ||
    { echo "lint.sh: no $build/compile_commands.json: configure a build first (cmake --preset release)" >&2; exit 2; }
  sources=()
  for f in "${files[@]}"; do [[ "$f" == *.cpp ]] && sources+=("$f"); done
  # Headers are checked through the sources that include them (HeaderFilterRegex).
  for f in "${sources[@]}"; do
    if ! nice -n 19 "$clang_tidy" -p "$build" --quiet "$f" 2>/dev/null; then status=1; fi
  done
  echo "clang-tidy: ${#sources[@]} sources checked" >&2
fi
exit "$status"
