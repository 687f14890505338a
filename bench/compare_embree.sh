#!/usr/bin/env bash
# Prism against Embree 3 on the RAYS.md ray set: checksums, per-pixel differences,
# ray bits and throughput, measured back to back in one session.
#
#   bench/compare_embree.sh [MESH ...]      default: the Stanford bunny and dragon
#
# Environment: THREADS (default 2), REPS (timed passes, default 5), PASSES (default 1:
# how many times to run the pair Embree, Prism; the best pass counts), OUT (default
# /tmp/prism-vs-embree), SHARED (default ../shared beside this repository), BUILD (the
# Embree harness build folder run.sh uses, default /tmp/embree-bench), RAYS=0 to skip
# the bitwise ray comparison (it dumps 3 x 32 MiB of rays per tracer and mesh),
# EXACT=0 to skip the exact check of the differing primary pixels (bench/exact_check.py),
# QUIET_WAIT (default 60): before each measurement wait up to that many seconds for the
# CPUs to be at least 90 % idle (other jobs' builds share this machine), PRISM (a prism
# binary to measure instead of building this checkout's, e.g. an earlier build for a
# before/after comparison in one session).
#
# run.sh installs libembree-dev with apt-get if it is missing and builds the harness.
# The machine is shared: the script prints `uptime` before every measurement; compare
# numbers only from the same run (see bench/README.md).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
shared=${SHARED:-$root/../shared}
rays_dir=$shared/bench/rays
threads=${THREADS:-2}
reps=${REPS:-5}
passes=${PASSES:-1}
out=${OUT:-/tmp/prism-vs-embree}
export BUILD=${BUILD:-/tmp/embree-bench}
if [ $# -eq 0 ]; then
  set -- "$shared/data/bunny/stanford-bunny.obj" "$shared/data/dragon/dragon_vrip.ply"
fi
mkdir -p "$out"

# Waits (up to $QUIET_WAIT s) until the CPUs were >= 90 % idle over half a second.
quiet() {
  python3 - "${QUIET_WAIT:-60}" <<'PY'
import sys, time
def sample():
    v = [int(x) for x in open("/proc/stat").readline().split()[1:9]]
    return v[3] + v[4], sum(v)
end = time.time() + float(sys.argv[1])
while True:
    i0, t0 = sample(); time.sleep(0.5); i1, t1 = sample()
    idle = (i1 - i0) / max(t1 - t0, 1)
    if idle >= 0.9 or time.time() > end:
        print(f"idle {100 * idle:.0f} %")
        break
PY
}

if [ -n "${PRISM:-}" ]; then
  prism=$PRISM
else
  (cd "$root" && cargo build --release --locked -p prism-cli)
  prism=$root/target/release/prism
fi

for mesh in "$@"; do
  name=$(basename "$mesh")
  for pass in $(seq 1 "$passes"); do
    echo "== $name, pass $pass: Embree ($(quiet); $(uptime))"
    # run.sh: --quality medium --reps 5 (its own fixed count), dumps to $out/embree-$name
    "$rays_dir/run.sh" "$mesh" "$threads" "$out/embree-$name" | tee "$out/$name.embree.$pass.txt"
    echo "== $name, pass $pass: Prism ($(quiet); $(uptime))"
    "$prism" bench rays "$mesh" --threads "$threads" --reps "$reps" --json --dump "$out/prism-$name" \
      >"$out/$name.prism.$pass.jsonl" 2>"$out/$name.prism.$pass.txt"
    cat "$out/$name.prism.$pass.txt" "$out/$name.prism.$pass.jsonl"
  done
  python3 "$rays_dir/tools/compare_dumps.py" "$out/embree-$name/${name}_medium" "$out/prism-$name/${name}_prism" \
    | tee "$out/$name.compare.txt" || true
  if [ "${EXACT:-1}" != 0 ]; then
    # Who is right where the primary primIDs differ: the exact closest hit, in rationals.
    python3 "$here/exact_check.py" "$mesh" "$out/embree-$name/${name}_medium" "$out/prism-$name/${name}_prism" \
      | tee "$out/$name.exact.txt" || true
  fi
  if [ "${RAYS:-1}" != 0 ]; then
    # The same rays bit for bit: both tracers write their rays once more, untimed.
    mkdir -p "$out/rays-$name"
    "$BUILD/bin/embree_bench" "$mesh" --threads "$threads" --quality medium --reps 1 --warmup 0 \
      --no-packets --no-streams --dump "$out/rays-$name" --dump-rays >/dev/null
    "$prism" bench rays "$mesh" --threads "$threads" --reps 1 --json --dump "$out/rays-$name" --dump-rays \
      >/dev/null 2>&1
    python3 "$here/compare_rays.py" "$out/rays-$name/${name}_medium" "$out/rays-$name/${name}_prism" \
      | tee "$out/$name.rays.txt" || true
  fi
done

echo
python3 "$here/embree_table.py" "$out" "$@" | tee "$out/summary.md"
