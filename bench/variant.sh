#!/usr/bin/env bash
# Build cluster_calls (or another program of the build, --target) with another
# kernels/planar_clusters.cpp, against a build's libraries and flags, in seconds instead of a
# whole build: for A/B runs of a change to the clustering kernel (bench/ab.sh).
#
#   bench/variant.sh KERNEL_CPP OUT [--build DIR] [--include DIR] [--target NAME]
#
# KERNEL_CPP: the variant's planar_clusters.cpp; OUT: the program to write. --build: the build
# whose flags and libraries it takes (default build/, where the target must have been built:
# `cmake --build build --target cluster_calls`). --include: a folder searched before the
# project's for the variant's headers (a kernels/radix_queue.h of its own, say). --target: the
# program to rebuild (default cluster_calls; cluster_bench for the issue's benchmark itself).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
include=""
target="cluster_calls"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$(cd "$2" && pwd)"; shift 2 ;;
    --include) include="$(cd "$2" && pwd)"; shift 2 ;;
    --target) target="$2"; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ ${#args[@]} -ne 2 ]; then
  echo "usage: bench/variant.sh KERNEL_CPP OUT [--build DIR] [--include DIR] [--target NAME]" >&2
  exit 2
fi
kernel="${args[0]}"
out="${args[1]}"
if [ ! -f "$kernel" ]; then
  echo "variant.sh: $kernel: no such file" >&2
  exit 1
fi
if [ ! -f "$build/build.ninja" ] || [ ! -x "$build/$target" ]; then
  echo "variant.sh: $build: no Ninja build with $target built in it (make build, or" \
       "cmake --build $build --target $target)" >&2
  exit 1
fi
# the kernel's compile flags, and the target's objects and libraries, as the build has them
read -r compile_flags objects link_libs < <(python3 - "$build" "$target" <<'EOF'
import json, re, shlex, sys
build, target = sys.argv[1], sys.argv[2]
flags = None
for e in json.load(open(f"{build}/compile_commands.json")):
    if e["file"].endswith("kernels/planar_clusters.cpp"):
        words = shlex.split(e["command"])[1:]
        # the flags but the output and the source
        keep, skip = [], False
        for w in words:
            if skip:
                skip = False
            elif w in ("-o", "-c"):
                skip = True
            else:
                keep.append(w)
        flags = keep
if flags is None:
    sys.exit("variant.sh: no compile command for kernels/planar_clusters.cpp")
ninja = open(f"{build}/build.ninja").read()
m = re.search(r"^build " + re.escape(target) + r": \S+ ([^|\n]*)[^\n]*\n((?:  .*\n)+)", ninja, re.M)
if m is None:
    sys.exit(f"variant.sh: no link rule for {target} in {build}/build.ninja")
# the rule's own objects (before the |), then its libraries
objects = [f"{build}/{o}" for o in m.group(1).split()]
libs = re.search(r"LINK_LIBRARIES = (.*)", m.group(2)).group(1).split()
libs = [l if l.startswith("/") or l.startswith("-") else f"{build}/{l}" for l in libs]
print(*(shlex.join(x).replace(" ", "\x1f") for x in (flags, objects, libs)))
EOF
)
IFS=$'\x1f' read -r -a cflags <<< "$compile_flags"
IFS=$'\x1f' read -r -a objs <<< "$objects"
IFS=$'\x1f' read -r -a libs <<< "$link_libs"
extra=()
if [ -n "$include" ]; then
  extra=(-I "$include")
fi
c++ "${extra[@]}" "${cflags[@]}" -o "$out" "$kernel" "${objs[@]}" "${libs[@]}"
echo "variant.sh: built $out ($target) from $kernel"
