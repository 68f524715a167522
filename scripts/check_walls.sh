#!/usr/bin/env bash
# check_walls.sh SOURCE_DIR: the walls between the layers (docs/architecture.md, "Walls"), checked
# on the #include lines of the tree. Prints every breach as file:line and exits 1 when there is one.
#   1. An algorithm core (plugins/<p>/src, plugins/<p>/include) includes no SDK header: the
#      vocabulary (trailscope/types/) yes, trailscope/packets.h, node.h, ... or host/ never.
#   2. libs/ and tools/ include no SDK header either (types, records, trail_wedge, trailsim and
#      eval are framework-free). tools/diagnostics is exempt, as tests/ is: developer programs that
#      may run a graph; nothing links them.
#   3. The framework (framework/) includes nothing of tools/ (trailscope/eval/, trailscope/trailsim/):
#      it writes run files through libs/records.
#   4. libs/ includes nothing of tools/ or of a plugin; trailsim includes nothing of eval.
#   5. No plugin includes another plugin's headers.
#   6. PCL is included only by ground_ransac (and its tests).
set -uo pipefail
src=${1:?usage: check_walls.sh SOURCE_DIR}
cd "$src" || exit 2
breaches=0
sdk='trailscope/(packets|packet|node|plugin|contract|params|port|option_binder|status|camera|pose|fingerprint)\.h|trailscope/(host|testing)/'
breach() {  # breach RULE GREP-OUTPUT
  [ -z "$2" ] && return
  echo "wall $1 breached:"
  echo "$2" | sed 's/^/  /'
  breaches=$((breaches + 1))
}
inc() {  # inc REGEX PATH...: the #include lines matching REGEX under PATHs
  local re=$1
  shift
  grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' "^\s*#\s*include\s*[<\"]($re)" "$@" \
    2>/dev/null
}
plugins=$(ls -d plugins/*/ 2>/dev/null | xargs -n1 basename)
cores=()
for p in $plugins; do
  for d in plugins/$p/src plugins/$p/include; do [ -d "$d" ] && cores+=("$d"); done
done
[ ${#cores[@]} -gt 0 ] && breach "1 (a core includes the SDK)" "$(inc "$sdk" "${cores[@]}")"
breach "2 (libs/ or tools/ include the SDK)" "$(inc "$sdk" libs tools | grep -v '^tools/diagnostics/')"
breach "3 (the framework includes tools/)" "$(inc 'trailscope/(eval|trailsim)/' framework)"
plugin_dirs=""
for p in $plugins; do
  for d in plugins/$p/include/trailscope/*/; do
    [ -d "$d" ] && plugin_dirs="$plugin_dirs|$(basename "$d")"
  done
done
plugin_dirs=${plugin_dirs#|}
breach "4 (libs/ include tools/ or a plugin)" \
  "$(inc "trailscope/(eval|trailsim)/${plugin_dirs:+|trailscope/($plugin_dirs)/}" libs)"
breach "4 (trailsim includes eval)" "$(inc 'trailscope/eval/' tools/trailsim)"
for p in $plugins; do
  own=""
  for d in plugins/$p/include/trailscope/*/; do [ -d "$d" ] && own="$own|$(basename "$d")"; done
  others=$(echo "$plugin_dirs" | tr '|' '\n' | grep -vxE "${own#|}" | paste -sd'|')
  [ -n "$others" ] && breach "5 (plugin $p includes another plugin)" \
    "$(inc "trailscope/($others)/" plugins/$p)"
done
breach "6 (PCL outside ground_ransac)" \
  "$(inc 'pcl/' framework libs tools cli ros $(for p in $plugins; do
       [ "$p" != ground_ransac ] && echo plugins/$p; done))"
if [ $breaches -gt 0 ]; then
  echo "$breaches wall(s) breached (docs/architecture.md, \"Walls\")"
  exit 1
fi
echo "walls hold: cores and libs/tools include no SDK header, the framework nothing of tools/," \
  "libs/ no tool or plugin, no plugin another, PCL only ground_ransac"
