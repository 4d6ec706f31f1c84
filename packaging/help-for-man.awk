# Reshapes a `synergy ... --help` usage block for help2man, which reads one "Usage:" line and
# further forms as "  or: ..." lines: a line starting "  synergy" becomes an "or:" line, and an
# indented continuation ("      [--threads T] ...") is joined to the line above. The rest passes.
BEGIN { usage = 1 }
usage && NR == 1 { line = $0; next }
usage && /^$/ { print line; usage = 0; print; next }
usage && /^ +synergy / { print line; sub(/^ +/, "  or: "); line = $0; next }
usage { sub(/^ +/, " "); line = line $0; next }
{ print }
END { if (usage) print line }
