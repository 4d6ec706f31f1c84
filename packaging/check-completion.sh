#!/usr/bin/env bash
# Test (ctest bash_completion): the bash completion offers exactly the commands and options that
# `synergy --help` and `synergy COMMAND --help` document, so the two cannot drift apart.
#   check-completion.sh SYNERGY_EXECUTABLE COMPLETION_FILE
set -euo pipefail
synergy=$1
# shellcheck source=/dev/null
source "$2"
status=0
# The options named in a help text (on stdin), without -h/--help.
options_in() {
  { grep -oE '(^|[][ ,|(])--?[a-z][a-z0-9-]*' || true; } | sed -E 's/^[][ ,|(]//' | { grep -vxE -- '--?h(elp)?' || true; } | sort -u
}

commands=$("$synergy" --help | sed -n '/^Commands:/,/^$/p' | awk 'NR > 1 && /^  [a-z]/ {print $1}' | sort)
completed=$(COMP_WORDS=(synergy ""); COMP_CWORD=1; _synergy; printf '%s\n' "${COMPREPLY[@]}" | grep -v '^-' | sort)
if [ "$commands" != "$completed" ]; then
  echo "commands: synergy --help lists [$(echo $commands)], the completion offers [$(echo $completed)]"
  status=1
fi
for cmd in $commands; do
  documented=$("$synergy" "$cmd" --help | grep -v xvfb-run | options_in)  # not xvfb-run's own
  offered=$(_synergy_options "$cmd" | tr ' ' '\n' | options_in)
  if [ "$documented" != "$offered" ]; then
    echo "synergy $cmd: --help documents [$(echo $documented)], the completion offers [$(echo $offered)]"
    status=1
  fi
done
[ $status -eq 0 ] && echo "completion matches the help of synergy and its $(echo $commands | wc -w) commands"
exit $status
