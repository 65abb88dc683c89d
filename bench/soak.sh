#!/usr/bin/env bash
# Soak: one render left running for MINUTES (many ~1 s passes, a checkpoint written every 10 s),
# its resident memory sampled every 5 s, then interrupted with SIGINT as a user would. Memory
# must stay flat: the script prints the RSS after warm-up, at the end, its range, and the
# least-squares drift in MiB per hour, and leaves the samples in build/soak/rss.csv.
#   bench/soak.sh [MINUTES] [SCENE]        (defaults: 30, scenes/showcase.json)
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=${1:-30}
scene=${2:-scenes/showcase.json}
threads=${THREADS:-2}
limit=$(awk -v m="$minutes" 'BEGIN { printf "%d", m * 60 }')  # seconds; MINUTES may be fractional
out=build/soak
mkdir -p "$out"
KOUSEN_TARGET=kousen ./scripts/build.sh >/dev/null
# The spp limit is far more than MINUTES allow: the render is stopped by the interrupt.
./build/kousen render "$scene" --width 256 --height 256 --spp 1048576 --threads "$threads" \
  --checkpoint "$out/soak.ckpt" --checkpoint-every 10 -q -o "$out/soak.exr" &
pid=$!
start=$(date +%s)
echo "seconds,rss_kib" > "$out/rss.csv"
while kill -0 "$pid" 2>/dev/null; do
  now=$(($(date +%s) - start))
  rss=$(awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  [[ -n $rss ]] && echo "$now,$rss" >> "$out/rss.csv"
  if ((now >= limit)); then kill -INT "$pid"; break; fi
  sleep 5
done
status=0
wait "$pid" || status=$?
echo "soak: render exited with status $status after $(($(date +%s) - start)) s (130: interrupted, as intended)"
python3 - "$out/rss.csv" <<'PY'
import csv, sys
rows = [(int(r["seconds"]), int(r["rss_kib"])) for r in csv.DictReader(open(sys.argv[1]))]
warm = [r for r in rows if r[0] >= 60] or rows  # the first minute loads the scene and warms up
t = [r[0] / 3600 for r in warm]
m = [r[1] / 1024 for r in warm]
n = len(t)
mt, mm = sum(t) / n, sum(m) / n
var = sum((x - mt) ** 2 for x in t)
slope = sum((x - mt) * (y - mm) for x, y in zip(t, m)) / var if var else 0.0
print(f"soak: {len(rows)} samples over {rows[-1][0]} s; after warm-up RSS {m[0]:.1f} MiB, "
      f"at the end {m[-1]:.1f} MiB, range {min(m):.1f}-{max(m):.1f} MiB, "
      f"drift {slope:+.2f} MiB/hour")
PY
