#!/usr/bin/env bash
# SAC behaviour data for one robot (docs/d4rl.md "SAC behaviour data"): synil_make_d4rl
# --behaviour sac with the settings of a profile (default config/d4rl_sac.yaml), niced, into
# OUT_DIR (default results/d4rl_sac/ROBOT). Run it again after a kill or a reboot: it resumes
# from OUT_DIR/sac_checkpoint.pt. The log goes to OUT_DIR/make_d4rl.log as well.
# Usage: scripts/make_d4rl_sac.sh hopper|half_cheetah|walker2d [OUT_DIR] [PROFILE]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
robot=${1:?usage: scripts/make_d4rl_sac.sh hopper|half_cheetah|walker2d [OUT_DIR] [PROFILE]}
out=${2:-$root/results/d4rl_sac/$robot}
profile=${3:-$root/config/d4rl_sac.yaml}
bin=${SYNIL_BIN:-$root/build/ws/devel/lib/synil}
args=$(/usr/bin/python3 - "$profile" "$robot" <<'PY'
import sys, yaml
path, robot = sys.argv[1], sys.argv[2]
p = yaml.safe_load(open(path))
s, d = p["sac"], p["d4rl"]
if robot not in s["env_steps"]:
    sys.exit(f"{path}: sac.env_steps has no entry for robot '{robot}'")
print(f"--env-steps {s['env_steps'][robot]} --random-steps {s['random_steps']} "
      f"--eval-every-steps {s['eval_every_steps']} --eval-episodes {s['eval_episodes']} "
      f"--checkpoint-every {s['checkpoint_every']} --threads {s['threads']} --seed {s['seed']} "
      f"--transitions {d['transitions']} --replay-transitions {d['replay_transitions']}")
PY
)
mkdir -p "$out"
# shellcheck disable=SC2086  # $args is a list of flags
nice -n 5 "$bin/synil_make_d4rl" --robot "$robot" --behaviour sac --out-dir "$out" $args \
  2>&1 | tee -a "$out/make_d4rl.log"
