#!/usr/bin/env bash
# prism farm on a real Slurm: a one-node cluster on loopback (slurm-cluster.sh),
# started here and stopped on exit, whatever happens.
#   (a) a farm render in 8 parts merges to the bytes of one `prism render`;
#   (b) again with one array task scancelled while it runs (it writes its
#       checkpoint on SIGTERM): status reports it, `prism farm resume` finishes
#       it from the checkpoint; another task is requeued while it runs and
#       resumes its checkpoint; the merge is still byte-identical;
#   (c) a part rendered after the scene's texture changed is refused at merge.
# Skips (exit 0, with a message) when not root or Slurm is not installed or
# does not start.
#
# PRISM        the binary (default target/debug/prism; it must have `farm`)
# FARM_SCENE   the scene of (a) and (b) (default scenes/cornell.toml)
# FARM_FLAGS   its render flags in (a) (default: --width 64 --height 64 --spp 16)
# FARM_KILL_FLAGS  in (b), long enough that a task can be cancelled while it
#              runs (default: --width 64 --height 64 --spp 1024)
# FARM_PARTS   parts (default 8)
# Scene C in full with a release binary, by hand:
#   PRISM=target/release/prism FARM_FLAGS= FARM_KILL_FLAGS= tests/farm/slurm.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
if [[ -z ${PRISM:-} ]]; then
    cargo build -p prism-cli --locked --quiet
fi
prism=$(realpath "${PRISM:-target/debug/prism}")
scene=$(realpath "${FARM_SCENE:-scenes/cornell.toml}")
read -r -a flags <<<"${FARM_FLAGS---width 64 --height 64 --spp 16}"
read -r -a kill_flags <<<"${FARM_KILL_FLAGS---width 64 --height 64 --spp 1024}"
parts=${FARM_PARTS:-8}

if [[ $(id -u) != 0 ]]; then
    echo "skipped: the Slurm farm test runs munged, slurmctld and slurmd, which needs root"
    exit 0
fi
for cmd in munged slurmctld slurmd sbatch squeue scancel scontrol; do
    if ! command -v "$cmd" >/dev/null; then
        echo "skipped: '$cmd' not found (apt-get install slurm-wlm munge)"
        exit 0
    fi
done

work=$(mktemp -d /tmp/prism-farm-test.XXXXXX)
export PRISM_SLURM_DIR=$work/cluster
# Not Slurm's default ports, so that a cluster already running here is left alone.
export PRISM_SLURMCTLD_PORT=${PRISM_SLURMCTLD_PORT:-6917} PRISM_SLURMD_PORT=${PRISM_SLURMD_PORT:-6918}
cleanup() {
    tests/farm/slurm-cluster.sh stop || true
    rm -rf "$work"
}
trap cleanup EXIT
if ! tests/farm/slurm-cluster.sh start; then
    echo "skipped: the Slurm cluster did not start (see the messages above)"
    exit 0
fi
# shellcheck disable=SC1091
. "$PRISM_SLURM_DIR/env"

fail() {
    echo "FAIL: $*" >&2
    exit 1
}

# The last `KEY = "ID"` of a farm folder's manifest.
job_id() {
    sed -n "s/^$2 = \"\\([0-9]*\\)\"\$/\\1/p" "$1/manifest.toml" | tail -n 1
}

# Waits until job (or array task) $1 has ended; prints its state.
wait_job() {
    local state=""
    for _ in $(seq 1500); do
        state=$(squeue -h -t all -j "$1" -o %T 2>/dev/null | sort -u | tr '\n' ' ' | sed 's/ $//')
        case "$state" in
            COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
                echo "$state"
                return 0
                ;;
        esac
        sleep 0.2
    done
    fail "job $1 did not end in 300 s (state '$state')"
}

t0=$SECONDS
echo "== (a) $parts parts of $(basename "$scene") ${flags[*]}: merged vs one render"
"$prism" render "$scene" -o "$work/one.exr" "${flags[@]}" -q
"$prism" farm slurm "$scene" -o "$work/a.exr" --parts "$parts" "${flags[@]}" -q
merge=$(job_id "$work/a.exr.farm" merge)
state=$(wait_job "$merge")
[[ $state == COMPLETED ]] || fail "merge job $merge ended $state: $(cat "$work"/a.exr.farm/logs/merge-*.log)"
"$prism" farm status "$work/a.exr.farm" | tail -n 1
cmp "$work/one.exr" "$work/a.exr" || fail "(a) the merged image differs from one render"
echo "cmp one.exr a.exr: identical ($((SECONDS - t0)) s)"

t0=$SECONDS
echo "== (b) again (${kill_flags[*]}), part 3 scancelled and part 5 requeued while they run, then prism farm resume"
"$prism" render "$scene" -o "$work/one-b.exr" "${kill_flags[@]}" -q
"$prism" farm slurm "$scene" -o "$work/b.exr" --parts "$parts" "${kill_flags[@]}" --pass-spp 1 --write-every 0 -q
dir=$work/b.exr.farm
array=$(job_id "$dir" array)
for _ in $(seq 1500); do
    [[ -f $dir/parts/part-003.exr.ckpt ]] && break
    sleep 0.2
done
[[ -f $dir/parts/part-003.exr.ckpt ]] || fail "part 3 never wrote a checkpoint"
scancel "${array}_3"
state=$(wait_job "${array}_3")
[[ $state == CANCELLED ]] || fail "task ${array}_3 ended $state, not CANCELLED (it finished first? use more --spp)"
status=$("$prism" farm status "$dir")
echo "$status"
grep -q "^part 3 .* partial, [0-9]* of [0-9]* samples, exit 3" <<<"$status" || fail "status does not report part 3 partial"
# Part 5 is requeued while it runs (as preemption with PreemptMode=REQUEUE does): SIGTERM,
# exit 3 with its checkpoint, then the same task again, which resumes it. Slurm holds a
# requeued job back for two minutes; StartTime=now lets it go at once.
for _ in $(seq 1500); do
    [[ -f $dir/parts/part-005.exr.ckpt ]] && break
    sleep 0.2
done
[[ -f $dir/parts/part-005.exr.ckpt ]] || fail "part 5 never wrote a checkpoint"
scontrol requeue "${array}_5"
for _ in $(seq 300); do
    [[ $(squeue -h -t all -j "${array}_5" -o %T) == PENDING ]] && break
    sleep 0.1
done
scontrol update JobId="${array}_5" StartTime=now
# Part 3 goes again; part 5 is Slurm's still, and the new merge waits for it too.
"$prism" farm resume "$dir" 2>&1 | tee "$work/resume.txt"
grep -q "^resubmitted part 3 as job array" "$work/resume.txt" || fail "resume did not resubmit part 3 alone"
merge=$(job_id "$dir" merge)
state=$(wait_job "$merge")
[[ $state == COMPLETED ]] || fail "merge job $merge ended $state: $(cat "$dir"/logs/merge-*.log)"
grep -q "part 3: resuming" "$dir/logs/part-3.log" || fail "part 3 did not resume its checkpoint: $(cat "$dir/logs/part-3.log")"
grep -q "DUE TO JOB REQUEUE" "$dir/logs/part-5.log" || fail "part 5 was not requeued: $(cat "$dir/logs/part-5.log")"
grep -q "part 5: resuming" "$dir/logs/part-5.log" || fail "requeued part 5 did not resume its checkpoint: $(cat "$dir/logs/part-5.log")"
grep -h "REQUEUE\|resuming\|interrupted" "$dir/logs/part-3.log" "$dir/logs/part-5.log"
"$prism" farm status "$dir" | tail -n 1
cmp "$work/one-b.exr" "$work/b.exr" || fail "(b) the resumed farm's image differs from one render"
echo "cmp one-b.exr b.exr: identical ($((SECONDS - t0)) s)"

t0=$SECONDS
echo "== (c) part 1 rendered after the scene's texture changed: refused at merge"
mkdir -p "$work/c/textures"
cp scenes/glass-and-mirrors.toml "$work/c/"
cp scenes/textures/tiles.png "$work/c/textures/"
dir=$work/c/c.exr.farm
# Held, so that the parts run one at a time, around the change.
"$prism" farm slurm "$work/c/glass-and-mirrors.toml" -o "$work/c/c.exr" --parts 2 --width 32 --height 24 --spp 4 -q \
    --sbatch-arg=--hold
array=$(job_id "$dir" array)
merge=$(job_id "$dir" merge)
scontrol release "${array}_0"
[[ $(wait_job "${array}_0") == COMPLETED ]] || fail "part 0 failed"
# Another machine's copy of the texture: another valid PNG.
"$prism" render scenes/whitted.toml -o "$work/c/textures/tiles.png" --width 8 --height 8 -q
scontrol release "${array}_1"
[[ $(wait_job "${array}_1") == COMPLETED ]] || fail "part 1 failed"
scontrol release "$merge"
state=$(wait_job "$merge")
log=$(cat "$dir"/logs/merge-*.log)
echo "merge job $merge: $state: $log"
[[ $state == FAILED ]] || fail "the merge of parts of two scenes did not fail"
grep -q "different scenes ('textures/tiles.png' differs" <<<"$log" || fail "the merge did not name the changed texture"
[[ ! -e $work/c/c.exr ]] || fail "the merge wrote an image"
echo "refused ($((SECONDS - t0)) s)"
echo "slurm farm tests passed"
