#!/usr/bin/env bash
# check_format.sh CLANG_FORMAT SOURCE_DIR: fails, naming each file, when a C++
# source under SOURCE_DIR differs from what CLANG_FORMAT makes of it.
set -euo pipefail
clang_format="$1"
cd "$2"
patterns=('*.cpp' '*.hpp' '*.h' '*.cc' '*.hpp.in')
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- "${patterns[@]}")
else  # a source tree without git: everything but build output and npm packages
  names=()
  for p in "${patterns[@]}"; do names+=(-o -name "$p"); done
  mapfile -t files < <(find . -path ./build -prune -o -path ./viewer/node_modules -prune -o \
    -type f \( "${names[@]:1}" \) -print)
fi
bad=0
for f in "${files[@]}"; do
  if ! "$clang_format" --style=file "$f" | cmp -s - "$f"; then
    echo "not formatted: $f (run: $clang_format -i $f)"
    bad=1
  fi
done
echo "checked ${#files[@]} files"
exit $bad
