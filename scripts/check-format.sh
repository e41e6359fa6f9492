#!/usr/bin/env bash
# Fails when a C++ file of the tree (tracked, or new and not ignored) is not formatted as
# .clang-format says (Google style, 100 columns). `bash scripts/check-format.sh --fix` formats
# them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT="${CLANG_FORMAT:-clang-format-14}"
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.cc' '*.h' | grep -E '^(src|apps|tests|bench|fuzz|examples|python)/')
if [ "${1:-}" = "--fix" ]; then
  "$CLANG_FORMAT" -i "${files[@]}"
  exit 0
fi
"$CLANG_FORMAT" --dry-run -Werror "${files[@]}"
echo "check-format: ${#files[@]} files formatted"
