#!/usr/bin/env bash
# Rewrites the parameter tables of the component READMEs: every block
#   <!-- parameters: CLASS -->
#   ...
#   <!-- /parameters -->
# becomes the output of `exabot_executor --describe-class CLASS --markdown` (what the ctest
# readme_parameter_tables compares). Each README is written atomically (a temp file in its own
# folder, renamed over it); a README whose blocks are current is not touched.
#
# usage: tools/update_readme_params.sh [README.md ...]
#   no argument: every README.md under components/ and robot_io/ that has a block
# environment: EXABOT_EXECUTOR  the executor (default: build/bin/exabot_executor of this tree)
# exit status: 0 done, 1 a class could not be described or a block is not closed, 2 bad usage
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${EXABOT_EXECUTOR:-$root/build/bin/exabot_executor}"
# --describe-class creates a DDS participant, as --check does: keep it on this host.
export ROS_LOCALHOST_ONLY="${ROS_LOCALHOST_ONLY:-1}"

case "${1:-}" in
  -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
  -*) echo "update_readme_params.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
if [[ ! -x "$exe" ]]; then
  echo "update_readme_params.sh: no executor at $exe (build it, or set EXABOT_EXECUTOR)" >&2
  exit 1
fi

readmes=("$@")
if (( ${#readmes[@]} == 0 )); then
  mapfile -t readmes < <(find "$root/components" "$root/robot_io" -name README.md -type f | sort)
fi

# The README `$1` with its blocks regenerated, on stdout.
render() {
  local readme="$1" line cls="" in_block=0
  while IFS= read -r line || [[ -n "$line" ]]; do
    if (( in_block )); then
      [[ "$line" == "<!-- /parameters -->" ]] && in_block=0
      continue
    fi
    if [[ "$line" =~ ^'<!-- parameters: '(.+)' -->'$ ]]; then
      cls="${BASH_REMATCH[1]}"
      "$exe" --describe-class "$cls" --markdown || { echo "$readme: cannot describe $cls" >&2; return 1; }
      in_block=1
      continue
    fi
    printf '%s\n' "$line"
  done < "$readme"
  if (( in_block )); then
    echo "$readme: the block of $cls has no closing <!-- /parameters -->" >&2
    return 1
  fi
}

tmp=""
trap '[[ -n "$tmp" ]] && rm -f "$tmp"' EXIT
for readme in "${readmes[@]}"; do
  grep -q '^<!-- parameters: .* -->$' "$readme" || continue
  tmp="$(mktemp "$(dirname "$readme")/.README.md.XXXXXX")"
  if ! render "$readme" > "$tmp"; then
    exit 1
  fi
  if cmp -s "$tmp" "$readme"; then
    rm -f "$tmp"
  else
    chmod --reference="$readme" "$tmp"
    mv -f "$tmp" "$readme"
    echo "updated $readme"
  fi
  tmp=""
done
