#!/usr/bin/env bash
# Why the archive is zstd: the same uncompressed tar of run folders compressed and decompressed
# by zstd -3 (what wetsweep archive uses, through libarchive), gzip -6 and xz -6, one thread
# each, taking turns twice; prints size and seconds of each. Debian's zstd, gzip and xz-utils.
#   bash studies/archive/codecs.sh RUN_FOLDERS_DIR [WORK_DIR]
set -euo pipefail
src=$1
work=${2:-/tmp/archive_codecs}
rm -rf "$work"
mkdir -p "$work"
tar -cf "$work/folders.tar" -C "$src" --exclude='*.sqlite*' .
raw=$(stat -c %s "$work/folders.tar")
secs() { /usr/bin/time -f "%e" -o "$work/t" "$@"; cat "$work/t"; }
printf "uncompressed tar: %.1f MB\n" "$(echo "$raw / 1000000" | bc -l)"
printf "| codec | turn | size (MB) | ratio | compress (s) | decompress (s) |\n|---|---|---|---|---|---|\n"
for turn in 1 2; do
  for codec in "zstd -3 -T1" "gzip -6" "xz -6 -T1"; do
    name=${codec%% *}
    c=$(secs sh -c "$codec -c '$work/folders.tar' > '$work/out.$name'")
    size=$(stat -c %s "$work/out.$name")
    d=$(secs sh -c "$name -dc '$work/out.$name' > /dev/null")
    printf "| %s | %d | %.1f | %.3f | %s | %s |\n" "$codec" "$turn" "$(echo "$size / 1000000" | bc -l)" \
      "$(echo "$size / $raw" | bc -l)" "$c" "$d"
  done
done
