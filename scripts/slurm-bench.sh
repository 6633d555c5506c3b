#!/usr/bin/env bash
# Submits `octoclear bench` to Slurm: a job array with one task per shard
# (`bench --shard I/N --resume`, so a requeued or re-submitted task continues from its
# journal) and a merge job that starts when every task has succeeded (`bench merge`).
# Prints the two job ids. Everything lives under --out, which must be on a filesystem that
# every node sees (the shards write DIR/shard-I, the merge writes DIR/merged).
#
#   scripts/slurm-bench.sh --shards N --out DIR [--binary PATH] [--sbatch-arg ARG]... \
#       [--] BENCH FLAGS...
#
#   --shards N       array tasks (shards), N >= 1
#   --out DIR        the bench's directory on the shared filesystem (required)
#   --binary PATH    the octoclear executable every node runs (default: octoclear on PATH,
#                    else build/apps/octoclear of this checkout); must be visible on every node
#   --sbatch-arg A   passed to both sbatch calls (repeatable), e.g. --sbatch-arg=--partition=cpu
#   BENCH FLAGS      the flags of `octoclear bench` except --out, --shard, --resume and
#                    --overwrite; --jobs J gives each task J threads and asks Slurm for
#                    --cpus-per-task=J
#
# Example: scripts/slurm-bench.sh --shards 20 --out /shared/bench1 -- --scenes 100 --repeats 5 --jobs 4
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() { sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "slurm-bench: $*" >&2; exit 2; }

shards=""
out=""
binary=""
sbatch_args=()
bench_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) [ $# -ge 2 ] || die "--shards needs a number"; shards="$2"; shift 2 ;;
    --shards=*) shards="${1#*=}"; shift ;;
    --out) [ $# -ge 2 ] || die "--out needs a directory"; out="$2"; shift 2 ;;
    --out=*) out="${1#*=}"; shift ;;
    --binary) [ $# -ge 2 ] || die "--binary needs a path"; binary="$2"; shift 2 ;;
    --binary=*) binary="${1#*=}"; shift ;;
    --sbatch-arg) [ $# -ge 2 ] || die "--sbatch-arg needs an argument"; sbatch_args+=("$2"); shift 2 ;;
    --sbatch-arg=*) sbatch_args+=("${1#*=}"); shift ;;
    -h|--help) usage ;;
    --) shift; bench_args+=("$@"); break ;;
    *) bench_args+=("$1"); shift ;;
  esac
done

[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards: expected a whole number from 1, got '${shards}'"
[ -n "$out" ] || die "--out: the bench's directory (on the shared filesystem) is required"
jobs=1
for ((i = 0; i < ${#bench_args[@]}; i++)); do
  case "${bench_args[$i]}" in
    --out|--out=*|--shard|--shard=*|--resume|--overwrite)
      die "${bench_args[$i]}: set by this script (give --out to the script; shards always resume)" ;;
    --jobs) jobs="${bench_args[$((i + 1))]:-}" ;;
    --jobs=*) jobs="${bench_args[$i]#*=}" ;;
  esac
done
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs: expected a whole number from 1, got '${jobs}'"
command -v sbatch >/dev/null 2>&1 || die "sbatch not found: install Slurm's clients (scripts/install-deps.sh --cluster)"

if [ -z "$binary" ]; then
  binary="$(command -v octoclear 2>/dev/null || true)"
  [ -n "$binary" ] || binary="$ROOT/build/apps/octoclear"
fi
[ -x "$binary" ] || die "--binary: '$binary' is not an executable"
binary="$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# The batch scripts, with every argument quoted, kept in DIR for the record.
quoted_bench=""
for a in "${bench_args[@]+"${bench_args[@]}"}"; do quoted_bench+=" $(printf '%q' "$a")"; done
cat > "$out/slurm-shard.sh" <<EOF
#!/usr/bin/env bash
# One shard of the bench: Slurm array task I of $shards.
set -euo pipefail
i="\${SLURM_ARRAY_TASK_ID:?not a Slurm array task}"
exec $(printf '%q' "$binary") bench$quoted_bench --shard "\$i/$shards" --resume --out $(printf '%q' "$out")/shard-"\$i"
EOF
merge_dirs=""
for ((i = 1; i <= shards; i++)); do merge_dirs+=" $(printf '%q' "$out/shard-$i")"; done
cat > "$out/slurm-merge.sh" <<EOF
#!/usr/bin/env bash
# Combines the $shards shards of the bench.
set -euo pipefail
exec $(printf '%q' "$binary") bench merge$merge_dirs --overwrite --out $(printf '%q' "$out")/merged
EOF
chmod +x "$out/slurm-shard.sh" "$out/slurm-merge.sh"

array_id="$(sbatch --parsable "${sbatch_args[@]+"${sbatch_args[@]}"}" --job-name=octoclear-bench \
  --array="1-$shards" --cpus-per-task="$jobs" --ntasks=1 \
  --output="$out/slurm-shard-%a.out" "$out/slurm-shard.sh")"
array_id="${array_id%%;*}"
merge_id="$(sbatch --parsable "${sbatch_args[@]+"${sbatch_args[@]}"}" --job-name=octoclear-bench-merge \
  --dependency="afterok:$array_id" --kill-on-invalid-dep=yes --cpus-per-task=1 --ntasks=1 \
  --output="$out/slurm-merge.out" "$out/slurm-merge.sh")"
merge_id="${merge_id%%;*}"
echo "array job $array_id ($shards shards, $jobs thread(s) each): $out/shard-1..$shards"
echo "merge job $merge_id (after the array succeeds): $out/merged"
echo "$array_id $merge_id" > "$out/slurm-jobs.txt"
