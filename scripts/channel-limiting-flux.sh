#!/usr/bin/env bash
# The limiting flux of narrow bonded channels (no steady fold): for each (L/d, W/d) given
# as arguments `L:W` (default: the rows of docs/channel.md, "The limiting flux by length
# and width"),
# `softfuse fold --limiting-flux` on the default and fine meshes, one CSV line per row:
# the bracket middles of both meshes and the quoted value with its bar. Offline: minutes
# per row on 2 cores (docs/channel.md gives each row's time).
set -euo pipefail
bin="${SOFTFUSE:-softfuse}"
rows=("$@")
if [ ${#rows[@]} -eq 0 ]; then
    rows=(2:0.5 4:1 4:2 8:0.5 8:1 8:2 8:4 8:8 16:1 16:2)
fi
echo "channel_length,channel_width,default_mesh,fine_mesh,limiting_flux,limiting_flux_err,seconds"
for row in "${rows[@]}"; do
    length="${row%%:*}"
    width="${row##*:}"
    start=$(date +%s)
    json=$("$bin" fold --channel-length "$length" --channel-width "$width" --limiting-flux \
        --time-budget 2h --memory-budget 8GB --json)
    echo "$json" | python3 -c '
import json, sys
d = json.load(sys.stdin)
def mid(m):
    b = m["choke_bracket"]
    return "%.5f" % (0.5 * (b["settles"] + b["chokes"])) if b else "none"
meshes = d["meshes"]
lim, err = d["limiting_flux"], d["limiting_flux_err"]
quoted = "%.5f,%.2e" % (lim, err) if lim is not None else "none,none"
print(",".join([str(d["channel_length"]), str(d["channel_width"]), mid(meshes[0]), mid(meshes[-1]), quoted, sys.argv[1]]))
' "$(( $(date +%s) - start ))"
done
