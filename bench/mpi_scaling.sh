#!/usr/bin/env bash
# MPI scaling on this machine: the Cornell box (512², 64 spp, path tracer) rendered by one
# process with 2 threads, and under mpirun by 1, 2 and 8 ranks of 1 thread (8 oversubscribe the
# 2 cores), interleaved REPS times (3 by default). Prints per configuration the medians of the
# whole process and of the render (--stats wall_s), the speed-ups, and the share of the render's
# CPU time the dealing of tiles cost (messages: receiving, packing, unpacking, sending, from
# --stats "distributed"). Every image is checked byte for byte against the one-process image.
#   bench/mpi_scaling.sh   (REPS=3 SPP=64 SIZE=512)
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${REPS:-3}
spp=${SPP:-64}
size=${SIZE:-512}
bin=build/kousen
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe)
[[ $(id -u) -eq 0 ]] && mpi+=(--allow-run-as-root)
args=(render scenes/cornell-box-path.json --width "$size" --height "$size" --spp "$spp" -q)
configs=("1 process x 2 threads|0|2" "1 rank x 1 thread|1|1" "2 ranks x 1 thread|2|1"
  "8 ranks x 1 thread|8|1")
cores=$(nproc)
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2}'; }
declare -A whole render share
for ((r = 0; r < reps; ++r)); do
  for c in "${configs[@]}"; do
    IFS='|' read -r name ranks threads <<<"$c"
    launcher=()
    ((ranks > 0)) && launcher=("${mpi[@]}" -np "$ranks")
    start=$(date +%s.%N)
    "${launcher[@]}" "$bin" "${args[@]}" --threads "$threads" -o "$work/$ranks.pfm" \
      --stats "$work/$ranks.json"
    end=$(date +%s.%N)
    whole[$name]+="$(echo "$end - $start" | bc) "
    read -r wall cost < <(python3 -c "
import json, sys
d = json.load(open('$work/$ranks.json'))
m = d.get('distributed', {})
busy = min($ranks * $threads, $cores) if $ranks else $threads
spent = m.get('rank0_messaging_s', 0) + m.get('other_ranks_messaging_s', 0)
print(d['wall_s'], spent / (d['wall_s'] * busy))")
    render[$name]+="$wall "
    share[$name]+="$cost "
    cmp -s "$work/$ranks.pfm" "$work/0.pfm" || { echo "$name: the image differs from one process's" >&2; exit 1; }
  done
done
med() { tr ' ' '\n' <<<"$1" | grep . | median; }
base1=$(med "${render[1 rank x 1 thread]}")
base2=$(med "${render[1 process x 2 threads]}")
echo "Cornell box ${size}², ${spp} spp, $reps interleaved runs, medians; images byte-identical"
echo "| configuration | whole process (s) | render (s) | vs 1 rank × 1 thread | vs 1 process × 2 threads | messaging share of the CPU time |"
echo "|---|---|---|---|---|---|"
for c in "${configs[@]}"; do
  name=${c%%|*}
  w=$(med "${whole[$name]}") t=$(med "${render[$name]}") s=$(med "${share[$name]}")
  printf '| %s | %.2f | %.2f | %.2f× | %.3f× | %.2f %% |\n' "${name//x/×}" "$w" "$t" \
    "$(echo "$base1 / $t" | bc -l)" "$(echo "$base2 / $t" | bc -l)" "$(echo "$s * 100" | bc -l)"
done
