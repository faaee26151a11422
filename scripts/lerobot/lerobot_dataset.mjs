// Reading a LeRobot dataset directory (v2.0/v2.1: one parquet file per episode; v3.0: episodes
// packed into shared files, indexed by meta/episodes/*.parquet) with hyparquet. meta/info.json
// drives everything: the features, fps and the data path template. Every error is a
// LerobotError naming the file, and the episode where there is one.
import fs from 'node:fs'
import path from 'node:path'
import { parquetMetadata, parquetReadObjects } from 'hyparquet'
import { compressors } from 'hyparquet-compressors'

export class LerobotError extends Error {}

export const SUPPORTED_VERSIONS = ['v2.0', 'v2.1', 'v3.0']
const NUMERIC_DTYPES = new Set(['float16', 'float32', 'float64', 'int8', 'int16', 'int32',
  'int64', 'uint8', 'uint16', 'uint32', 'uint64', 'bool'])
// Per-step fields kept beside s and a when the dataset has them (LeRobot's names).
export const STEP_FIELDS = ['next.reward', 'next.done', 'next.success']

function fail(message) { throw new LerobotError(message) }

function readJson(file) {
  let text
  try { text = fs.readFileSync(file, 'utf8') } catch (e) { fail(`${file}: cannot read (${e.code || e.message})`) }
  try { return JSON.parse(text) } catch (e) { fail(`${file}: not valid JSON (${e.message})`) }
}

function readJsonLines(file) {
  let text
  try { text = fs.readFileSync(file, 'utf8') } catch (e) { fail(`${file}: cannot read (${e.code || e.message})`) }
  return text.split('\n').map((line, i) => [line.trim(), i + 1]).filter(([line]) => line)
    .map(([line, n]) => {
      try { return JSON.parse(line) } catch (e) { fail(`${file}:${n}: not valid JSON (${e.message})`) }
    })
}

// Python's str.format for the templates LeRobot writes: {name} and {name:0Nd}.
export function formatTemplate(template, values, where) {
  return template.replace(/\{([a-z_]+)(?::0?(\d+)d)?\}/g, (_, name, width) => {
    if (!(name in values)) fail(`${where}: the path template '${template}' uses {${name}}, which synil does not know`)
    const text = String(values[name])
    return width ? text.padStart(Number(width), '0') : text
  })
}

function where(file, episode) {
  return episode === undefined ? file : `${file} (episode ${episode})`
}

// Reads the columns of a parquet file as row objects. A file that is missing, truncated or
// otherwise not decodable is an error naming it (and the episode it should hold).
export function readParquetRows(file, columns, episode) {
  let bytes
  try { bytes = fs.readFileSync(file) } catch (e) {
    fail(`${where(file, episode)}: cannot read the parquet file (${e.code || e.message})`)
  }
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength)
  let metadata
  try { metadata = parquetMetadata(buffer) } catch (e) {
    fail(`${where(file, episode)}: truncated or corrupt parquet file (${e.message})`)
  }
  const topLevel = topLevelColumns(metadata)
  for (const column of columns) {
    if (!topLevel.has(column)) {
      fail(`${where(file, episode)}: missing feature '${column}' (the file has: ${[...topLevel].join(', ')})`)
    }
  }
  return { buffer, metadata, read: async () => {
    try {
      return await parquetReadObjects({ file: buffer, metadata, columns, compressors, utf8: true })
    } catch (e) {
      fail(`${where(file, episode)}: truncated or corrupt parquet file (${e.message})`)
    }
  } }
}

// The names of the schema's top-level fields (a list column is one field with children).
export function topLevelColumns(metadata) {
  const names = new Set()
  const schema = metadata.schema
  let i = 1
  function skip(index) {
    const children = schema[index].num_children || 0
    let next = index + 1
    for (let c = 0; c < children; ++c) next = skip(next)
    return next
  }
  while (i < schema.length) {
    names.add(schema[i].name)
    i = skip(i)
  }
  return names
}

// A feature's value on one row as an array of numbers (scalars are length 1).
function valuesOf(value) {
  if (value === null || value === undefined) return null
  if (Array.isArray(value) || ArrayBuffer.isView(value)) return Array.from(value, toNumber)
  return [toNumber(value)]
}

function toNumber(v) {
  if (typeof v === 'bigint') return Number(v)
  if (typeof v === 'boolean') return v ? 1 : 0
  return v
}

function featureWidth(name, feature, infoPath) {
  const shape = feature.shape
  if (!Array.isArray(shape) || shape.length === 0 || !shape.every((d) => Number.isInteger(d) && d > 0)) {
    fail(`${infoPath}: feature '${name}' has shape ${JSON.stringify(shape)}; synil reads 1-D numeric features`)
  }
  if (shape.length !== 1) {
    fail(`${infoPath}: feature '${name}' has shape ${JSON.stringify(shape)}; synil reads 1-D numeric features`)
  }
  return shape[0]
}

function featureNames(name, feature, width) {
  let names = feature.names
  if (names && !Array.isArray(names) && typeof names === 'object') names = Object.values(names)[0]
  if (Array.isArray(names) && names.length === 1 && Array.isArray(names[0])) names = names[0]
  if (Array.isArray(names) && names.length === width && names.every((n) => typeof n === 'string')) {
    return names.map((n) => `${name}.${n}`)
  }
  return Array.from({ length: width }, (_, i) => `${name}[${i}]`)
}

// What a dataset directory holds, from meta/info.json: checked before any data file is opened.
export function openDataset(root, options = {}) {
  const infoPath = path.join(root, 'meta', 'info.json')
  const info = readJson(infoPath)
  const version = info.codebase_version
  if (!SUPPORTED_VERSIONS.includes(version)) {
    fail(`${infoPath}: unknown codebase_version ${JSON.stringify(version)} (synil reads ${SUPPORTED_VERSIONS.join(', ')})`)
  }
  const features = info.features
  if (!features || typeof features !== 'object') fail(`${infoPath}: no 'features'`)
  if (typeof info.data_path !== 'string') fail(`${infoPath}: no 'data_path' template`)
  const numeric = Object.keys(features).filter((k) => NUMERIC_DTYPES.has(features[k].dtype))
  const requireFeature = (key, role) => {
    if (!(key in features)) {
      fail(`${infoPath}: unknown feature '${key}' (${role}); its numeric features are: ${numeric.join(', ')}`)
    }
    if (!NUMERIC_DTYPES.has(features[key].dtype)) {
      fail(`${infoPath}: feature '${key}' (${role}) has dtype '${features[key].dtype}'; synil reads numeric features only`)
    }
    return { key, width: featureWidth(key, features[key], infoPath) }
  }
  let stateKeys = options.stateKeys && options.stateKeys.length ? options.stateKeys : null
  if (!stateKeys) {
    if (!('observation.state' in features)) {
      fail(`${infoPath}: missing feature 'observation.state'; name the state features to concatenate (its numeric features are: ${numeric.join(', ')})`)
    }
    stateKeys = ['observation.state']
  }
  const state = stateKeys.map((k) => requireFeature(k, 'state'))
  const actionKey = options.actionKey || 'action'
  if (!(actionKey in features)) fail(`${infoPath}: missing feature '${actionKey}' (the action)`)
  const action = requireFeature(actionKey, 'action')
  const stepFields = STEP_FIELDS.filter((k) => k in features)
  const kept = ['episode_index', 'frame_index', 'timestamp', 'task_index'].filter((k) => k in features)
  for (const k of ['episode_index', 'timestamp']) {
    if (!kept.includes(k)) fail(`${infoPath}: missing feature '${k}'`)
  }
  return {
    root, infoPath, info, version, fps: info.fps,
    state, action, stepFields, kept,
    stateNames: state.flatMap((f) => featureNames(f.key, features[f.key], f.width)),
    actionNames: featureNames(action.key, features[action.key], action.width),
  }
}

// The episodes with their lengths and the data file holding each: v2.x from meta/episodes.jsonl,
// v3.0 from meta/episodes/chunk-*/file-*.parquet.
export async function listEpisodes(ds) {
  const { root, info, infoPath } = ds
  if (ds.version.startsWith('v2')) {
    const file = path.join(root, 'meta', 'episodes.jsonl')
    const chunksSize = info.chunks_size || 1000
    return readJsonLines(file).map((e, i) => {
      if (!Number.isInteger(e.episode_index) || !Number.isInteger(e.length)) {
        fail(`${file}:${i + 1}: an episode without an integer episode_index and length`)
      }
      const chunk = Math.floor(e.episode_index / chunksSize)
      const rel = formatTemplate(info.data_path, { episode_chunk: chunk, episode_index: e.episode_index,
        chunk_index: chunk }, infoPath)
      return { episode: e.episode_index, length: e.length, tasks: e.tasks || [], file: path.join(root, rel) }
    })
  }
  const dir = path.join(root, 'meta', 'episodes')
  const files = []
  const walk = (d) => {
    let entries
    try { entries = fs.readdirSync(d, { withFileTypes: true }) } catch (e) {
      fail(`${d}: cannot read the v3.0 episode index (${e.code || e.message})`)
    }
    for (const entry of entries.sort((a, b) => a.name.localeCompare(b.name))) {
      const p = path.join(d, entry.name)
      if (entry.isDirectory()) walk(p)
      else if (entry.name.endsWith('.parquet')) files.push(p)
    }
  }
  walk(dir)
  if (!files.length) fail(`${dir}: no episode index files (*.parquet)`)
  const episodes = []
  const columns = ['episode_index', 'length', 'data/chunk_index', 'data/file_index']
  for (const file of files) {
    const reader = readParquetRows(file, columns)
    const hasTasks = topLevelColumns(reader.metadata).has('tasks')
    const rows = await parquetReadObjects({ file: reader.buffer, metadata: reader.metadata,
      columns: hasTasks ? [...columns, 'tasks'] : columns, compressors, utf8: true })
      .catch((e) => fail(`${file}: truncated or corrupt parquet file (${e.message})`))
    for (const r of rows) {
      const episode = Number(r.episode_index)
      const rel = formatTemplate(info.data_path, { chunk_index: Number(r['data/chunk_index']),
        file_index: Number(r['data/file_index']), episode_index: episode }, infoPath)
      episodes.push({ episode, length: Number(r.length), tasks: r.tasks ? Array.from(r.tasks) : [],
        file: path.join(root, rel) })
    }
  }
  return episodes.sort((a, b) => a.episode - b.episode)
}

// Task texts by task_index: v2.x meta/tasks.jsonl, v3.0 meta/tasks.parquet (the task text is
// pandas' index column there). Missing task files are no error: tasks are labels, not data.
export async function readTasks(ds) {
  const tasks = {}
  if (ds.version.startsWith('v2')) {
    const file = path.join(ds.root, 'meta', 'tasks.jsonl')
    if (!fs.existsSync(file)) return tasks
    for (const t of readJsonLines(file)) tasks[t.task_index] = t.task
    return tasks
  }
  const file = path.join(ds.root, 'meta', 'tasks.parquet')
  if (!fs.existsSync(file)) return tasks
  const reader = readParquetRows(file, ['task_index'])
  const rows = await parquetReadObjects({ file: reader.buffer, metadata: reader.metadata, compressors, utf8: true })
    .catch((e) => fail(`${file}: truncated or corrupt parquet file (${e.message})`))
  for (const r of rows) {
    const text = r.task ?? r.__index_level_0__
    if (text !== undefined) tasks[Number(r.task_index)] = String(text)
  }
  return tasks
}

// One episode's steps: s (the state features concatenated), a, and the kept per-step fields.
// Throws naming the file and episode for a missing column, a row whose width is not info.json's
// shape, rows of another episode, or a row count that is not the episode index's length.
export async function readEpisode(ds, entry, fileCache) {
  const columns = [...ds.state.map((f) => f.key), ds.action.key, ...ds.kept, ...ds.stepFields]
  const label = where(entry.file, entry.episode)
  let rows
  if (ds.version.startsWith('v2')) {
    rows = await readParquetRows(entry.file, columns, entry.episode).read()
  } else {
    let all = fileCache.get(entry.file)
    if (!all) {
      all = await readParquetRows(entry.file, columns, entry.episode).read()
      fileCache.clear()  // v3.0 files are read in episode order: keep only the current one
      fileCache.set(entry.file, all)
    }
    rows = all.filter((r) => Number(r.episode_index) === entry.episode)
  }
  if (rows.length !== entry.length) {
    fail(`${label}: ${rows.length} rows, the episode index says length ${entry.length}`)
  }
  const steps = rows.map((row, r) => {
    if (ds.version.startsWith('v2') && Number(row.episode_index) !== entry.episode) {
      fail(`${label}: row ${r} has episode_index ${row.episode_index}`)
    }
    const take = (f) => {
      const v = valuesOf(row[f.key])
      if (v === null) fail(`${label}: row ${r}: feature '${f.key}' is null`)
      if (v.length !== f.width) {
        fail(`${label}: row ${r}: feature '${f.key}' has ${v.length} values, info.json's shape is [${f.width}]`)
      }
      return v
    }
    const s = ds.state.flatMap(take)
    const a = take(ds.action)
    const scalar = (k) => {
      const v = valuesOf(row[k])
      if (v === null || v.length !== 1) fail(`${label}: row ${r}: '${k}' is not one value`)
      return v[0]
    }
    const extra = {}
    for (const k of [...ds.kept, ...ds.stepFields]) extra[k] = scalar(k)
    return { s, a, extra }
  })
  return steps
}
