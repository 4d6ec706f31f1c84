#!/usr/bin/env bash
# Test (ctest bash_completion): the bash completion offers exactly the commands, benchmarks and
# options that `synergy --help` and `synergy COMMAND [BENCHMARK] --help` document, and completes
# option values and operands by kind. Both come from the program's option tables; this checks
# that the generated completion and its function agree with them.
#   check-completion.sh SYNERGY_EXECUTABLE COMPLETION_FILE
set -euo pipefail
synergy=$1
# shellcheck source=/dev/null
source "$2"
status=0
fail() { echo "$*"; status=1; }
# The options named in a help text (on stdin), without -h/--help.
options_in() {
  { grep -oE '(^|[][ ,|(])--?[a-z][a-z0-9-]*' || true; } | sed -E 's/^[][ ,|(]//' | { grep -vxE -- '--?h(elp)?' || true; } | sort -u
}
# What _synergy offers for the words given (the last is the one being completed).
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  _synergy
  printf '%s\n' "${COMPREPLY[@]}" | sort
}
compare_options() {  # LABEL HELP-TEXT OFFERED
  local documented offered
  documented=$(options_in <<<"$2")
  offered=$(tr ' ' '\n' <<<"$3" | options_in)
  [ "$documented" = "$offered" ] || fail "$1: --help documents [$(echo $documented)], the completion offers [$(echo $offered)]"
}

commands=$("$synergy" --help | sed -n '/^Commands:/,/^$/p' | awk 'NR > 1 && /^  [a-z]/ {print $1}' | sort)
completed=$(complete_words synergy "" | grep -v '^-' | sort)
[ "$commands" = "$completed" ] ||
  fail "commands: synergy --help lists [$(echo $commands)], the completion offers [$(echo $completed)]"
checked=0
for cmd in $commands; do
  subs=$(_synergy_subcommands "$cmd")
  if [ -z "$subs" ]; then
    compare_options "synergy $cmd" "$("$synergy" "$cmd" --help | grep -v xvfb-run)" "$(_synergy_options "$cmd")"
    checked=$((checked + 1))
    continue
  fi
  listed=$("$synergy" "$cmd" --help | sed -n 's/^\(Usage:\|      \) synergy '"$cmd"' \([a-z-]*\).*/\2/p' | sort)
  [ "$listed" = "$(tr ' ' '\n' <<<"$subs" | sort)" ] ||
    fail "synergy $cmd: --help lists [$(echo $listed)], the completion offers [$subs]"
  for sub in $subs; do
    compare_options "synergy $cmd $sub" "$("$synergy" "$cmd" "$sub" --help)" "$(_synergy_options "$cmd" "$sub")"
    checked=$((checked + 1))
  done
done

# Values and operands by kind, in a directory with one file of each.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
touch a.json b.bvh c.amc d.txt
mkdir e
expect() {  # WANTED WORDS...
  local wanted=$1 got
  shift
  got=$(complete_words "$@" | tr '\n' ' ')
  [ "$got" = "$wanted " ] || fail "completing [$*]: expected [$wanted], got [${got% }]"
}
expect "a.json e" synergy simulate ""                      # a scenario
expect "a.json e" synergy simulate --model ""              # a model
expect "e" synergy simulate a.json --out ""                # a directory
expect "" synergy simulate a.json --threads ""             # a number: nothing
expect "b.bvh c.amc e" synergy learn -o x.json ""          # captures, after an option's value
expect "a.json e" synergy export-csv ""                    # the model, then the directory
expect "e" synergy export-csv a.json ""
expect "avc1" synergy render a.json --codec a              # the codecs
expect "b.bvh e" synergy bench io --repeat 2 ""            # bench io: BVH files
expect "a.json e" synergy bench avoidance --no-give-way "" # a flag takes no value
expect "--json" synergy bench learn --j
[ $status -eq 0 ] && echo "completion matches the help of synergy and its $checked commands and benchmarks"
exit $status
