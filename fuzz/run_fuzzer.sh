#!/usr/bin/env bash
# run_fuzzer.sh FUZZER SEED_DIR[;SEED_DIR...]: a short, reproducible fuzz run.
# Fixed seed, capped runs and time; a fresh corpus under the build tree so
# nothing is written into the sources. Non-zero exit on any crash or leak,
# and on a seed folder that is missing or empty.
set -euo pipefail
fuzzer=$1
corpus=$(mktemp -d "${TMPDIR:-/tmp}/shoal-corpus.XXXXXX")
trap 'rm -rf "$corpus"' EXIT
IFS=';' read -ra dirs <<<"$2"
# A seed folder that is missing or gives no seed is an error, not a
# silently smaller corpus.
for d in "${dirs[@]}"; do
  if [ ! -d "$d" ]; then
    echo "run_fuzzer.sh: seed folder $d does not exist" >&2
    exit 2
  fi
  n=$(find "$d" -maxdepth 1 -type f -size -64k | wc -l)
  if [ "$n" -eq 0 ]; then
    echo "run_fuzzer.sh: seed folder $d has no file under 64 KiB" >&2
    exit 2
  fi
  find "$d" -maxdepth 1 -type f -size -64k -exec cp {} "$corpus"/ \;
done
# Not exec: the trap must still remove the corpus; set -e passes the
# fuzzer's exit status on.
"$fuzzer" -seed=1 -runs=60000 -max_total_time=20 -max_len=8192 -rss_limit_mb=2048 \
  -print_final_stats=1 "$corpus"
