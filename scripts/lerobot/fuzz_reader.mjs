#!/usr/bin/env node
// A short mutation fuzz of the LeRobot reader (lerobot_dataset.mjs): copies of one episode file
// with random bytes overwritten, truncated or extended are read as the converter reads them. Every
// outcome must be a result or a LerobotError naming the file; anything else (another exception,
// ...) is printed and the exit status is 1. A case that takes long is counted, not failed: a
// corrupted length can send hyparquet into a long allocation before it throws (docs/lerobot.md).
// usage: fuzz_reader.mjs DATASET_DIR SECONDS [SEED]
import fs from 'node:fs'
import os from 'node:os'
import path from 'node:path'
import { LerobotError, listEpisodes, openDataset, readEpisode } from './lerobot_dataset.mjs'

const [root, secondsArg, seedArg] = process.argv.slice(2)
if (!root || !secondsArg) {
  console.error('usage: fuzz_reader.mjs DATASET_DIR SECONDS [SEED]')
  process.exit(2)
}
let seed = Number(seedArg || 1) >>> 0
const random = () => {  // xorshift32: reproducible from the seed
  seed ^= seed << 13; seed >>>= 0; seed ^= seed >>> 17; seed ^= seed << 5; seed >>>= 0
  return seed / 4294967296
}
const ds = openDataset(root)
const [entry] = await listEpisodes(ds)
const original = fs.readFileSync(entry.file)
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'synil_lerobot_fuzz_'))
const target = path.join(dir, path.basename(entry.file))
const deadline = Date.now() + Number(secondsArg) * 1000
const counts = { read: 0, named: 0, other: 0, slow: 0 }
let slowest = 0
let cases = 0
try {
  while (Date.now() < deadline) {
    ++cases
    let bytes = Buffer.from(original)
    const kind = Math.floor(random() * 3)
    if (kind === 0) {
      const n = 1 + Math.floor(random() * 16)
      for (let i = 0; i < n; ++i) bytes[Math.floor(random() * bytes.length)] = Math.floor(random() * 256)
    } else if (kind === 1) {
      bytes = bytes.subarray(0, Math.floor(random() * bytes.length))
    } else {
      const at = Math.floor(random() * bytes.length)
      bytes = Buffer.concat([bytes.subarray(0, at), Buffer.alloc(1 + Math.floor(random() * 64), Math.floor(random() * 256)), bytes.subarray(at)])
    }
    fs.writeFileSync(target, bytes)
    if (process.env.FUZZ_TRACE) fs.writeSync(2, `case ${cases} kind ${kind} size ${bytes.length}\n`)
    const start = Date.now()
    try {
      await readEpisode(ds, { ...entry, file: target }, new Map())
      ++counts.read
    } catch (e) {
      if (e instanceof LerobotError && e.message.includes(target)) ++counts.named
      else { ++counts.other; console.log(`case ${cases} (kind ${kind}): ${e && e.stack}`) }
    }
    const took = Date.now() - start
    slowest = Math.max(slowest, took)
    if (took > 5000) ++counts.slow
  }
} finally {
  fs.rmSync(dir, { recursive: true, force: true })
}
console.log(`seed ${seedArg || 1}: ${cases} cases: ${counts.read} read (bytes changed inside values), ` +
  `${counts.named} named errors, ${counts.other} other; ${counts.slow} took over 5 s (slowest ${(slowest / 1000).toFixed(1)} s)`)
process.exit(counts.other ? 1 : 0)
