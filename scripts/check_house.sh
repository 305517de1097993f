#!/usr/bin/env bash
# The house rules, checked on the tree (run from anywhere; CI runs it):
#   - sim/ is split into parts: no source directly in sim/src, and docs/architecture.md names
#     every part of sim/ and every folder of apps/;
#   - README.md is at most 220 lines;
#   - no commit id, issue number or dated run in Markdown (CHANGELOG.md aside) or code comments;
#   - no non-test source over 700 lines, no function over 100 lines (universal-ctags);
#   - the C++ sources pass `clang-format --dry-run -Werror` (.clang-format).
# Prints every breach and exits 1 when there is one. --no-format skips the clang-format check.
set -uo pipefail
cd "$(dirname "$0")/.."
format=1
for a in "$@"; do
  case "$a" in
    --no-format) format=0 ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "check_house.sh: unknown option $a (see --help)" >&2; exit 2 ;;
  esac
done
fail=0
breach() { echo "house: $*"; fail=1; }

# 1. The layout.
if [[ -d sim/src ]] && [[ -n "$(ls -A sim/src)" ]]; then breach "sim/src holds files: $(ls sim/src | tr '\n' ' ')"; fi
for d in sim/*/ apps/*/; do
  d=${d%/}
  case "$d" in sim/testing) continue ;; esac
  grep -q "${d#*/}" docs/architecture.md || breach "docs/architecture.md does not name $d"
done
for d in sim/*/; do
  d=${d%/}
  [[ $d == sim/testing ]] && continue
  for sub in include src test; do [[ -d $d/$sub ]] || breach "$d has no $sub/"; done
done

# 2. The README.
lines=$(wc -l < README.md)
(( lines <= 220 )) || breach "README.md has $lines lines (at most 220)"

# 3. No history in docs or comments: a hex word of 7-40 characters with a digit and a letter,
# an issue reference, or a dated run (this script is not scanned: it holds the patterns).
history='\b(?=[0-9a-f]*[0-9])(?=[0-9a-f]*[a-f])[0-9a-f]{7,40}\b|[Ii]ssues? #?[0-9]+|\(#[0-9]+\)|\b2026\b'
while IFS= read -r hit; do breach "history in docs: $hit"; done < <(
  git ls-files '*.md' | grep -v '^CHANGELOG.md$' | xargs -r grep -nP "$history")
sources=$(git ls-files '*.cc' '*.h' '*.cpp' '*.in' '*CMakeLists.txt' '*.cmake' '*.sh' '*.py' | grep -vE '^fuzz/corpus/|^scripts/check_house.sh$')
while IFS= read -r hit; do breach "history in a comment: $hit"; done < <(
  echo "$sources" | xargs -r grep -nP "(//|^\s*#|/\*|^\s*\*).*($history)")

# 4. Sizes.
non_test=$(git ls-files '*.cc' '*.h' '*.cpp' | grep -vE '(^|/)tests?/|_test\.cc$|^fuzz/')
while read -r n f; do
  [[ $f == total ]] && continue
  (( n > 700 )) && breach "$f has $n lines (at most 700)"
done < <(echo "$non_test" | xargs wc -l)
if command -v ctags > /dev/null && ctags --version 2>/dev/null | grep -q Universal; then
  tags=$(mktemp)
  echo "$non_test" | xargs ctags --c++-kinds=f --fields=+ne -o "$tags"
  while IFS= read -r hit; do breach "function over 100 lines: $hit"; done < <(
    awk -F'\t' '{ line = ""; end = ""
      for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) line = substr($i, 6); if ($i ~ /^end:/) end = substr($i, 5) }
      if (line != "" && end != "" && end - line + 1 > 100) print $2 ":" line " " $1 " (" end - line + 1 " lines)" }' "$tags")
  rm -f "$tags"
else
  echo "house: universal-ctags not installed: function sizes not checked"
fi

# 5. Format.
if (( format )); then
  formatter=$(command -v clang-format-14 || command -v clang-format || true)
  if [[ -n $formatter ]]; then
    git ls-files '*.cc' '*.h' '*.cpp' | xargs "$formatter" --dry-run -Werror 2> /tmp/check_house_format.$$ ||
      breach "clang-format: $(grep -c 'error:' /tmp/check_house_format.$$) lines to reformat (clang-format -i on the files in: $(grep -oE '^[^:]+' /tmp/check_house_format.$$ | sort -u | head -5 | tr '\n' ' ')...)"
    rm -f /tmp/check_house_format.$$
  else
    echo "house: clang-format not installed: format not checked"
  fi
fi

if (( fail )); then echo "house: breaches found"; exit 1; fi
echo "house: all rules hold"
