#!/usr/bin/env bash
# A farm render on a real Ray cluster on this machine (issue 17): a head node
# and a second worker node, one CPU each, every Ray server on loopback.
#  1. `prism farm ray SCENE --parts N --address auto` (which runs `python -m
#     prism.farm ray`): its EXR must be `cmp`-identical to `prism render`'s.
#  2. Again, with the worker process running a part killed (SIGKILL) mid-part:
#     Ray runs the part again, the image is still byte-identical, and the
#     driver names the killed pid among the parts started again.
# `ray stop` runs however this ends.
#
# VENV: a virtual environment with the prism wheel and ray (default
# target/farm-venv); PRISM: the CLI (default target/debug/prism).
# FARM_SCENE (default scenes/cornell.toml), FARM_PARTS (8) and FARM_FLAGS
# (the render flags of both renders, default a reduced scene C: "--width 128
# --height 128 --spp 256"; FARM_FLAGS= renders the scene as its file says).
set -euo pipefail
cd "$(dirname "$0")/../.."

venv=${VENV:-target/farm-venv}
py="$venv/bin/python"
ray="$venv/bin/ray"
prism=${PRISM:-target/debug/prism}
scene=${FARM_SCENE:-scenes/cornell.toml}
parts=${FARM_PARTS:-8}
read -r -a flags <<< "${FARM_FLAGS---width 128 --height 128 --spp 256}"
for f in "$py" "$ray" "$prism" "$scene"; do
    [[ -e $f ]] || { echo "tests/farm/ray.sh: $f is missing (VENV, PRISM, FARM_SCENE)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/prism-farm-ray.XXXXXX)
# Ray's token authentication: a token of our own (what `ray get-auth-token
# --generate` makes, 32 random bytes in hex), in this run's folder, not ~/.ray.
export RAY_AUTH_TOKEN_PATH=$work/token
# Ray takes the loopback address as the node's with this (its setting for
# one-machine clusters), so its servers listen on 127.0.0.1 only.
export RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0
cleanup() {
    "$ray" stop >/dev/null 2>&1 || true
    rm -rf "$work"
}
trap cleanup EXIT
(umask 077 && "$py" -c 'import secrets; print(secrets.token_hex(32))' > "$RAY_AUTH_TOKEN_PATH")
port=$("$py" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
store=$((200 * 1024 * 1024))  # object store per node: the bundle and the parts' films

echo "== ray start --head on 127.0.0.1:$port, and a second worker node"
start=$(date +%s.%N)
"$ray" start --head --node-ip-address=127.0.0.1 --port="$port" --num-cpus=1 --object-store-memory=$store \
    --include-dashboard=false --disable-usage-stats > "$work/head.log" 2>&1 \
    || { cat "$work/head.log" >&2; exit 1; }
# The setting above makes `ray start` refuse a second node (it is meant for
# one-node clusters), and without it `ray start` turns --node-ip-address
# 127.0.0.1 into the machine's network address. So the worker node is `ray
# start` itself with that one conversion left out: every server on loopback.
env -u RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER "$py" - start --address="127.0.0.1:$port" --node-ip-address=127.0.0.1 \
    --num-cpus=1 --object-store-memory=$store --disable-usage-stats > "$work/worker.log" 2>&1 <<'PY' \
    || { cat "$work/worker.log" >&2; exit 1; }
import sys
from ray._private import services
services.resolve_ip_for_localhost = lambda host: host
from ray.scripts.scripts import main
sys.argv[0] = "ray"
main()
PY
"$py" - <<'PY'
import time, ray
ray.init(address="auto", log_to_driver=False, logging_level="warning")
for _ in range(100):
    if sum(n["Alive"] for n in ray.nodes()) == 2:
        break
    time.sleep(0.2)
alive = [n for n in ray.nodes() if n["Alive"]]
assert len(alive) == 2, f"expected 2 Ray nodes, found {len(alive)}"
print(f"nodes: {len(alive)}, at {sorted(n['NodeManagerAddress'] for n in alive)}; CPUs: {ray.cluster_resources()['CPU']:g}")
PY
printf 'cluster up in %.1f s\n' "$(awk -v a="$start" -v b="$(date +%s.%N)" "BEGIN{print b-a}")"
if command -v ss >/dev/null; then
    # Every listening socket of a Ray process is on loopback.
    wide=$(ss -ltnpH | grep -E 'raylet|gcs_server|ray::|python' | awk '{print $4}' | grep -vE '^(127\.0\.0\.1|\[::ffff:127\.0\.0\.1\]|\[::1\]):' || true)
    [[ -z $wide ]] || { echo "Ray listens beyond loopback: $wide" >&2; exit 1; }
    echo "every Ray server listens on loopback"
fi

timed() {  # timed LABEL CMD...: runs CMD, prints its wall time
    local t0 rc=0
    t0=$(date +%s.%N)
    "${@:2}" || rc=$?
    printf '%s: %.1f s\n' "$1" "$(awk -v a="$t0" -v b="$(date +%s.%N)" "BEGIN{print b-a}")"
    return $rc
}

echo "== prism render (the reference)"
timed "prism render" "$prism" render "$scene" "${flags[@]}" -o "$work/ref.exr" -q

# The first run goes through the CLI (`prism farm ray` hands its arguments to
# this interpreter's `python -m prism.farm ray`), the second straight to Python.
cli=(env PRISM_PYTHON="$py" "$prism" farm ray "$scene" --parts "$parts" --address auto "${flags[@]}")
farm=("$py" -m prism.farm ray "$scene" --parts "$parts" --address auto "${flags[@]}")
echo "== prism farm ray ${cli[*]:5} -o farm.exr"
timed "farm render" "${cli[@]}" -o "$work/farm.exr" 2> "$work/farm.err" || { cat "$work/farm.err" >&2; exit 1; }
tr '\r' '\n' < "$work/farm.err" | grep -E 'parts done, 100%|wrote'
cmp "$work/ref.exr" "$work/farm.exr"
echo "cmp ref.exr farm.exr: identical ($(stat -c %s "$work/farm.exr") bytes)"

echo "== again, killing the worker process of a running part"
t0=$(date +%s.%N)
"${farm[@]}" -o "$work/killed.exr" 2> "$work/killed.err" &
driver=$!
victim=
for _ in $(seq 1 1200); do
    # Ray names a worker process by the task it runs.
    pid=$(pgrep -f '^ray::render_part' | head -1 || true)
    if [[ -n $pid ]]; then
        # Well into the part: a part tells the driver it started (and waits
        # for the answer) before it renders; it renders for seconds.
        sleep 0.5
        if [[ $(tr -d '\0' < "/proc/$pid/cmdline" 2>/dev/null) == ray::render_part* ]]; then
            kill -KILL "$pid"
            victim=$pid
            echo "killed pid $pid while it ran a part ($(ps -o etimes= -p "$driver" | tr -d ' ') s into the farm render)"
            break
        fi
    fi
    sleep 0.05
done
rc=0
wait "$driver" || rc=$?
printf 'farm render with a kill: %.1f s\n' "$(awk -v a="$t0" -v b="$(date +%s.%N)" "BEGIN{print b-a}")"
[[ $rc == 0 ]] || { cat "$work/killed.err" >&2; exit 1; }
[[ -n $victim ]] || { echo "found no running part to kill" >&2; exit 1; }
tr '\r' '\n' < "$work/killed.err" | grep -E 'started again|parts done, 100%|wrote'
grep -q "started again (attempt 2): its worker (pid $victim on " "$work/killed.err" \
    || { echo "the driver saw no retry of the part pid $victim ran" >&2; cat "$work/killed.err" >&2; exit 1; }
cmp "$work/ref.exr" "$work/killed.exr"
echo "cmp ref.exr killed.exr: identical: the part pid $victim ran was run again"
