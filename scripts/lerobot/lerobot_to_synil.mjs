#!/usr/bin/env node
// A LeRobot dataset (v2.0, v2.1, v3.0) as synil's CSV, for loadDataset's `--format lerobot`
// (docs/lerobot.md). Writes into OUT_DIR:
//   demonstrations.csv  episode,s_0..,a_0..   synil's demonstration CSV (episode = episode_index)
//   steps.csv           episode,frame_index,timestamp,task_index[,reward][,done][,success]
//   dataset.json        codebase_version, fps, robot_type, the features read, the state and
//                       action names, tasks, and per episode its length, tasks and data file
// Values are written as JavaScript's shortest round-trip text of the double, so a float32 read
// back with strtod is the same number. Exit 2 with one line "error: ..." on bad input.
import fs from 'node:fs'
import path from 'node:path'
import { LerobotError, listEpisodes, openDataset, readEpisode, readTasks } from './lerobot_dataset.mjs'

const USAGE = `usage: lerobot_to_synil.mjs DATASET_DIR OUT_DIR [--state KEY[,KEY...]] [--action KEY]
  DATASET_DIR  a LeRobot dataset (meta/info.json, data/...)
  --state      the state features, concatenated in this order (default: observation.state)
  --action     the action feature (default: action)`

function parseArgs(argv) {
  const positional = []
  const options = {}
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i]
    if (a === '--help' || a === '-h') { console.log(USAGE); process.exit(0) }
    if (a === '--state' || a === '--action') {
      if (i + 1 >= argv.length) throw new LerobotError(`${a} needs a value`)
      const value = argv[++i]
      if (a === '--state') options.stateKeys = value.split(',').map((k) => k.trim()).filter(Boolean)
      else options.actionKey = value
    } else if (a.startsWith('--')) {
      throw new LerobotError(`unknown option ${a}\n${USAGE}`)
    } else positional.push(a)
  }
  if (positional.length !== 2) throw new LerobotError(`expected DATASET_DIR and OUT_DIR\n${USAGE}`)
  return { dataset: positional[0], out: positional[1], options }
}

const STEP_COLUMNS = { 'next.reward': 'reward', 'next.done': 'done', 'next.success': 'success' }

async function main() {
  const { dataset, out, options } = parseArgs(process.argv.slice(2))
  const ds = openDataset(dataset, options)
  const episodes = await listEpisodes(ds)
  if (!episodes.length) throw new LerobotError(`${dataset}: the episode index lists no episodes`)
  const tasks = await readTasks(ds)
  fs.mkdirSync(out, { recursive: true })
  const demos = fs.openSync(path.join(out, 'demonstrations.csv'), 'w')
  const steps = fs.openSync(path.join(out, 'steps.csv'), 'w')
  const sDim = ds.state.reduce((n, f) => n + f.width, 0)
  const header = ['episode', ...Array.from({ length: sDim }, (_, i) => `s_${i}`),
    ...Array.from({ length: ds.action.width }, (_, i) => `a_${i}`)]
  fs.writeSync(demos, header.join(',') + '\n')
  const stepKeys = ['frame_index', 'timestamp', 'task_index', ...ds.stepFields]
  fs.writeSync(steps, ['episode', ...stepKeys.map((k) => STEP_COLUMNS[k] || k)].join(',') + '\n')
  const cache = new Map()
  const listed = []
  for (const entry of episodes) {
    const rows = await readEpisode(ds, entry, cache)
    const demoLines = []
    const stepLines = []
    rows.forEach((row, t) => {
      demoLines.push(`${entry.episode},${row.s.join(',')},${row.a.join(',')}`)
      const extra = stepKeys.map((k) => (k in row.extra ? row.extra[k] : k === 'frame_index' ? t : ''))
      stepLines.push(`${entry.episode},${extra.join(',')}`)
    })
    if (rows.length) {
      fs.writeSync(demos, demoLines.join('\n') + '\n')
      fs.writeSync(steps, stepLines.join('\n') + '\n')
    }
    listed.push({ episode_index: entry.episode, length: entry.length, tasks: entry.tasks,
      file: path.relative(dataset, entry.file) })
  }
  fs.closeSync(demos)
  fs.closeSync(steps)
  const summary = {
    codebase_version: ds.version, fps: ds.fps, robot_type: ds.info.robot_type ?? null,
    state_features: ds.state.map((f) => f.key), action_feature: ds.action.key,
    state_names: ds.stateNames, action_names: ds.actionNames,
    step_fields: ds.stepFields, tasks, episodes: listed,
  }
  fs.writeFileSync(path.join(out, 'dataset.json'), JSON.stringify(summary, null, 1) + '\n')
}

main().catch((e) => {
  if (e instanceof LerobotError) {
    process.stderr.write(`error: ${e.message}\n`)
    process.exit(2)
  }
  process.stderr.write(`error: ${e.stack || e}\n`)
  process.exit(1)
})
