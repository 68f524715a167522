#!/usr/bin/env bash
# scripts/tidy_changed.sh BUILD [BASE]: clang-tidy (.clang-tidy, the house dialect) over the C++ files
# the change BASE..HEAD touches (BASE defaults to HEAD~1), for CI. A touched header is checked through
# the source file of the same name beside it, when there is one. Only the folders listed in
# TIDY_FOLDERS are checked: the folders whose names already follow the dialect (the renames land
# folder by folder; `make lint` shows what the rest of the tree still has). Any finding fails.
# At most TIDY_MAX_FILES files (default 24, about 3 minutes on two cores) are checked; the rest are
# named, not silently dropped.
set -euo pipefail
build=$1
base=${2:-HEAD~1}
max=${TIDY_MAX_FILES:-24}
TIDY_FOLDERS=${TIDY_FOLDERS:-"plugins/depth_sfm tests/plugins/depth_sfm benchmarks/depth_sfm"}
cd "$(dirname "$0")/.."
if ! git rev-parse -q --verify "$base^{commit}" >/dev/null; then
  echo "tidy_changed: no commit $base to compare with (shallow clone?); clang-tidy not run"
  exit 0
fi
[ -f "$build/compile_commands.json" ] || { echo "tidy_changed: $build/compile_commands.json missing"; exit 1; }
files=()
for f in $(git diff --name-only --diff-filter=AMR "$base" HEAD -- '*.cpp' '*.h'); do
  in=0
  for d in $TIDY_FOLDERS; do case $f in "$d"/*) in=1 ;; esac; done
  [ $in = 1 ] || continue
  case $f in
    *.h) for c in "${f%.h}.cpp" "$(dirname "$(dirname "$f")")/src/$(basename "${f%.h}").cpp"; do
           [ -f "$c" ] && files+=("$c")
         done ;;
    *) files+=("$f") ;;
  esac
done
mapfile -t files < <(printf '%s\n' "${files[@]+"${files[@]}"}" | grep -v '^$' | sort -u)
# Only files the build compiles (a header-only folder has nothing to check on its own).
checked=()
for f in "${files[@]+"${files[@]}"}"; do
  grep -q "\"file\": \"$(pwd)/$f\"" "$build/compile_commands.json" && checked+=("$f")
done
if [ ${#checked[@]} -eq 0 ]; then
  echo "tidy_changed: no touched file in the checked folders ($TIDY_FOLDERS)"
  exit 0
fi
if [ ${#checked[@]} -gt "$max" ]; then
  echo "tidy_changed: ${#checked[@]} touched files, checking the first $max; not checked here:"
  printf '  %s\n' "${checked[@]:$max}"
  checked=("${checked[@]:0:$max}")
fi
echo "tidy_changed: clang-tidy over ${#checked[@]} file(s)"
# Findings in headers count only inside the checked folders (shared test helpers are not renamed yet).
header_filter="/($(echo $TIDY_FOLDERS | tr ' ' '|'))/"
run-clang-tidy -p "$build" -quiet -j2 -header-filter="$header_filter" "${checked[@]/#/$(pwd)/}" >/tmp/tidy_changed.$$ 2>&1 || {
  grep -E 'error:|warning:' /tmp/tidy_changed.$$ | sort -u
  echo "tidy_changed: clang-tidy findings above"
  rm -f /tmp/tidy_changed.$$
  exit 1
}
rm -f /tmp/tidy_changed.$$
echo "tidy_changed: no findings"
