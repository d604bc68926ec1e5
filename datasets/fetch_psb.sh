#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Fetch the full Princeton Shape Benchmark (version 1: 1,814 models) from its official site and
# unpack it as DEST/benchmark/db/N/mN/mN.off with the classification files in
# DEST/benchmark/classification/v1/ (plinth sweep reads that layout and the base classes).
#
#   datasets/fetch_psb.sh DEST            download (the official address, then the Internet
#                                         Archive's copy of it) and unpack
#   datasets/fetch_psb.sh DEST --zip FILE unpack a psb_v1.zip downloaded before
#
# The PSB is for academic research use (see its README); it is not part of plinth.
set -eu

usage() {
  echo "usage: $0 DEST [--zip psb_v1.zip]" >&2
  exit 2
}
[ $# -ge 1 ] || usage
dest=$1
shift
zip=""
if [ $# -gt 0 ]; then
  [ "$1" = "--zip" ] && [ $# -eq 2 ] || usage
  zip=$2
  [ -f "$zip" ] || { echo "$0: $zip: no such file" >&2; exit 2; }
fi

# already there: nothing to do
if [ -f "$dest/benchmark/classification/v1/base/train.cla" ] && [ -d "$dest/benchmark/db" ]; then
  echo "$dest/benchmark: already unpacked"
  exit 0
fi
mkdir -p "$dest"

# the archive: given, or downloaded to DEST/psb_v1.zip (a partial download is removed)
if [ -z "$zip" ]; then
  zip="$dest/psb_v1.zip"
  if [ ! -f "$zip" ]; then
    fetched=""
    for url in \
        "https://shape.cs.princeton.edu/benchmark/download.cgi?file=download/psb_v1.zip" \
        "https://shape.cs.princeton.edu/benchmark/download/psb_v1.zip" \
        "https://web.archive.org/web/2019/http://shape.cs.princeton.edu/benchmark/download/psb_v1.zip"; do
      echo "downloading $url"
      if curl -fL --retry 3 -o "$zip.part" "$url"; then
        mv "$zip.part" "$zip"
        fetched=yes
        break
      fi
      rm -f "$zip.part"
    done
    [ -n "$fetched" ] || { echo "$0: could not download the PSB from any address" >&2; exit 1; }
  fi
fi

# the archive checked whole, then unpacked beside a marker-free temporary folder and moved in
if command -v unzip >/dev/null 2>&1; then
  unzip -tq "$zip" >/dev/null || { echo "$0: $zip: a damaged zip archive" >&2; exit 1; }
  rm -rf "$dest/.unpacking"
  unzip -q "$zip" -d "$dest/.unpacking"
else
  python3 -m zipfile -t "$zip" >/dev/null || { echo "$0: $zip: a damaged zip archive" >&2; exit 1; }
  rm -rf "$dest/.unpacking"
  python3 -m zipfile -e "$zip" "$dest/.unpacking"
fi
root=$(find "$dest/.unpacking" -type d -name db -path "*/benchmark/db" | head -n 1)
if [ -z "$root" ] || [ ! -f "$(dirname "$root")/classification/v1/base/train.cla" ]; then
  rm -rf "$dest/.unpacking"
  echo "$0: $zip: no benchmark/db and benchmark/classification/v1/base/train.cla inside" >&2
  exit 1
fi
rm -rf "$dest/benchmark"
mv "$(dirname "$root")" "$dest/benchmark"
rm -rf "$dest/.unpacking"

# what arrived
models=$(find "$dest/benchmark/db" -name 'm*.off' | wc -l)
echo "$dest/benchmark: $models models"
if [ "$models" -ne 1814 ]; then
  echo "$0: note: PSB version 1 has 1,814 models" >&2
fi
echo "sweep it with: plinth sweep --objects $dest/benchmark/db --longest-side 0.2 --envs ... --db ..."
