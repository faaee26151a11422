#!/usr/bin/env node
// The LeRobot tests' second, independent reader (test/unit/test_lerobot_io.cpp): every
// data/**/*.parquet of a dataset read with parquet-wasm (the Rust arrow-rs Parquet reader
// compiled to WebAssembly) and apache-arrow, rows grouped by their episode_index column, written
// as synil's CSV `episode,s_*,a_*` (s = observation.state, a = action). It shares no code with
// lerobot_to_synil.mjs (hyparquet) and reads neither info.json's templates nor the episode index.
import fs from 'node:fs'
import path from 'node:path'
import { createRequire } from 'node:module'
import { tableFromIPC } from 'apache-arrow'
import * as parquetWasm from 'parquet-wasm/esm'

const [root, outPath] = process.argv.slice(2)
if (!root || !outPath) {
  console.error('usage: reference_read.mjs DATASET_DIR OUT.csv')
  process.exit(2)
}
const require = createRequire(import.meta.url)
parquetWasm.initSync({ module: fs.readFileSync(require.resolve('parquet-wasm/esm/parquet_wasm_bg.wasm')) })

const files = []
const walk = (dir) => {
  for (const entry of fs.readdirSync(dir, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
    const p = path.join(dir, entry.name)
    if (entry.isDirectory()) walk(p)
    else if (entry.name.endsWith('.parquet')) files.push(p)
  }
}
walk(path.join(root, 'data'))

const episodes = new Map()  // episode_index -> lines, in file and row order
for (const file of files) {
  const table = tableFromIPC(parquetWasm.readParquet(new Uint8Array(fs.readFileSync(file))).intoIPCStream())
  const state = table.getChild('observation.state')
  const action = table.getChild('action')
  const episode = table.getChild('episode_index')
  for (let r = 0; r < table.numRows; ++r) {
    const e = Number(episode.get(r))
    const values = [...Array.from(state.get(r).toArray()), ...Array.from(action.get(r).toArray())]
    if (!episodes.has(e)) episodes.set(e, [])
    episodes.get(e).push(`${e},${values.join(',')}`)
  }
}
const first = episodes.values().next().value
const width = first[0].split(',').length - 1
const stateWidth = tableWidth(files[0], 'observation.state')
const header = ['episode', ...Array.from({ length: stateWidth }, (_, i) => `s_${i}`),
  ...Array.from({ length: width - stateWidth }, (_, i) => `a_${i}`)]
const lines = [header.join(',')]
for (const e of [...episodes.keys()].sort((a, b) => a - b)) lines.push(...episodes.get(e))
fs.writeFileSync(outPath, lines.join('\n') + '\n')

function tableWidth(file, column) {
  const table = tableFromIPC(parquetWasm.readParquet(new Uint8Array(fs.readFileSync(file))).intoIPCStream())
  return table.getChild(column).get(0).toArray().length
}
