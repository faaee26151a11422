// synil_convert: demonstration datasets between synil bags, robomimic/D4RL HDF5 and CSV, and the
// recovery of unfinished or truncated bags.
//
// Exit codes: 0 ok; 2 bad input (the message names the file and what is wrong); 1 internal error.
#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/data/bag_io.h"
#include "synil/data/dataset_io.h"
#include "synil/eval/doctor_curation.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/doctor_report.h"
#include "synil/io/hdf5_io.h"

namespace {

using synil::kExitBadInput;
using synil::kExitInternal;
using synil::kExitOk;

const char* kUsage =
    R"(usage: synil_convert --input PATH --output PATH --to bags|robomimic|d4rl|csv
                     [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--obs-keys K1,K2,..]
                     [--filter-key KEY] [--topics topics.yaml] [--compression none|lz4]
                     [--trim-idle] [--drop DOCTOR.json:fail|warn] [--keep-top K]
                     [--doctor DOCTOR.json]
       synil_convert --reindex FILE.bag.active [--output FILE.bag]

Converts a demonstration dataset between formats, or recovers an unfinished bag.

  --input PATH         a directory of synil bags, a bag, a robomimic or D4RL HDF5 file, or a
                       CSV 'episode,s_0..,a_0..' (format by content unless --format is given)
  --format F           force the input format
  --obs-keys K1,K2     robomimic input: the obs/<key> datasets that form the state, in order
                       (default: the keys synil wrote, else all keys of the first demo, sorted)
  --filter-key KEY     robomimic input: only the demos listed in mask/KEY
  --topics FILE        bag input with real-robot topics: the pairing config (config/topics.yaml)
  --to bags            OUTPUT is a directory, one synil bag per episode (never overwritten)
  --to robomimic       OUTPUT.hdf5 in robomimic's layout with operator/tier/train/valid masks
  --to d4rl            OUTPUT.hdf5 in D4RL's schema
  --to csv             OUTPUT.csv, synil_score's input format (episode,s_*,a_*)
  --compression C      --to bags: none (default) or lz4
  --drop FILE:SEV      leave out the episodes whose worst finding in the synil_doctor report
                       FILE is at least SEV (fail or warn)
  --keep-top K         keep only the K best-ranked episodes of the doctor report
  --doctor FILE        the doctor report for --keep-top/--trim-idle (when --drop gives none)
  --trim-idle          cut idle heads and tails: the report's suggested trims, or, without a
                       report, the same rule synil_doctor applies (docs/doctor.md)
                       A curated copy carries its record: OUTPUT/curation.json (bags) or
                       OUTPUT.curation.json, naming every episode dropped or trimmed and why
  --reindex FILE       recover what can be recovered from an unindexed or truncated bag (e.g.
                       a .bag.active left by a crash) into --output (default: FILE without
                       .active, or NAME.reindexed.bag); FILE itself is not modified
  -h, --help           this text

Files are written to OUTPUT.partial.XXXXXX and renamed when complete.
exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, output, to, reindex, compression = "none", doctor;
  synil::DatasetLoadOptions load;
  synil::CurationOptions curation;
  bool curated() const { return curation.trimIdle || curation.drop || curation.keepTop > 0; }
};

// "FILE:SEV" (the last ':' separates, so FILE may hold colons).
void parseDrop(const std::string& value, Options& o) {
  const size_t colon = value.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw synil::InputError("--drop: expected DOCTOR.json:fail or DOCTOR.json:warn, got '" + value +
                            "'");
  o.doctor = value.substr(0, colon);
  o.curation.drop = true;
  o.curation.dropAt = synil::parseSeverity(value.substr(colon + 1), "--drop");
}

Options parseOptions(int argc, char** argv) {
  Options o;
  synil::CommandLine args(argc, argv, kUsage, {"--trim-idle"});
  std::string doctorFlag;
  while (args.next()) {
    if (args.is("--trim-idle"))
      o.curation.trimIdle = true;
    else if (args.is("--drop"))
      parseDrop(args.value(), o);
    else if (args.is("--keep-top"))
      o.curation.keepTop = args.integer(1);
    else if (args.is("--doctor"))
      doctorFlag = args.value();
    else if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--output"))
      o.output = args.value();
    else if (args.is("--to"))
      o.to = args.value();
    else if (args.is("--reindex"))
      o.reindex = args.value();
    else if (args.is("--compression"))
      o.compression = args.value();
    else if (synil::parseDatasetLoadOption(args, o.load))
      continue;
    else
      args.unknown();
  }
  if (!doctorFlag.empty()) {
    if (!o.doctor.empty() && o.doctor != doctorFlag)
      throw synil::InputError("--doctor and --drop name different reports");
    o.doctor = doctorFlag;
  }
  if (o.curation.keepTop > 0 && o.doctor.empty())
    throw synil::InputError("--keep-top needs a doctor report (--doctor FILE or --drop FILE:SEV)");
  if (!o.reindex.empty()) {
    if (!o.input.empty() || !o.to.empty() || o.curated())
      throw synil::InputError("--reindex takes only --output (see --help)");
    return o;
  }
  synil::requireOption(o.input, "--input");
  synil::requireOption(o.output, "--output");
  if (o.to != "bags" && o.to != "robomimic" && o.to != "d4rl" && o.to != "csv")
    throw synil::InputError("--to must be bags, robomimic, d4rl or csv (got '" + o.to + "')");
  return o;
}

// synil_score's input: episode,s_0..,a_0.. with 17 significant digits (exact doubles).
void writeDemonstrationRows(std::FILE* out, const synil::Dataset& d) {
  std::fputs("episode", out);
  for (int i = 0; i < d.stateDim; ++i) std::fprintf(out, ",s_%d", i);
  for (int i = 0; i < d.actionDim; ++i) std::fprintf(out, ",a_%d", i);
  std::fputs("\n", out);
  std::set<std::string> used;
  for (const synil::Episode& e : d.episodes) {
    std::string name = e.name.empty() ? "episode" : e.name;
    for (char& c : name)
      if (c == ',' || c == '\n' || c == '\r') c = '_';
    const std::string base = name;
    for (int k = 1; used.count(name); ++k) name = base + "_" + std::to_string(k);
    used.insert(name);
    for (long t = 0; t < e.steps(); ++t) {
      std::fputs(name.c_str(), out);
      for (int i = 0; i < d.stateDim; ++i) std::fprintf(out, ",%.17g", e.states(t, i));
      for (int i = 0; i < d.actionDim; ++i) std::fprintf(out, ",%.17g", e.actions(t, i));
      std::fputs("\n", out);
    }
  }
}

void writeDemonstrationCsv(const std::string& path, const synil::Dataset& d) {
  synil::writeCFileAtomically(path, [&](std::FILE* out) { writeDemonstrationRows(out, d); });
}

std::string summary(const synil::Dataset& d) {
  std::map<std::string, long> perOperator;
  long successes = 0;
  for (const synil::Episode& e : d.episodes) {
    ++perOperator[e.info.operatorId.empty() ? "(unknown)" : e.info.operatorId];
    successes += e.info.success ? 1 : 0;
  }
  std::ostringstream out;
  out << d.episodes.size() << " episodes, " << d.totalSteps() << " steps, state dim " << d.stateDim
      << ", action dim " << d.actionDim << ", " << successes << " successful; "
      << "operators:";
  for (const auto& [op, count] : perOperator) out << " " << op << "=" << count;
  return out.str();
}

int reindex(const Options& o) {
  const synil::ReindexResult r = synil::reindexBag(o.reindex, o.output);
  std::cout << "synil_convert: recovered " << r.messages << " messages (" << r.stateActions
            << " StateAction) from " << o.reindex << " into " << r.output << "\n";
  if (!r.hasMetadata)
    std::cout << "synil_convert: the bag has no episode metadata (it is written at close): "
                 "operator, task, seed and success are unknown\n";
  return kExitOk;
}

// The curated copy's record, beside it (inside a bag directory, which readers skip).
std::string curationRecordPath(const Options& o) {
  return o.to == "bags" ? o.output + "/curation.json" : o.output + ".curation.json";
}

int convert(const Options& o) {
  // A curated copy reads bag by bag like synil_doctor, so a bag that cannot be read is left out
  // (and recorded) instead of stopping the copy of the others.
  synil::DoctorInput in;
  if (o.curated())
    in = synil::loadDoctorInput(o.input, o.load);
  else
    in.data = synil::loadDataset(o.input, o.load);
  synil::Dataset d = std::move(in.data);
  std::string record;
  if (o.curated()) {
    const synil::DoctorReport report =
        o.doctor.empty() ? synil::DoctorReport{} : synil::loadDoctorJson(o.doctor);
    synil::CurationResult c = synil::curateDataset(d, o.doctor.empty() ? nullptr : &report,
                                                   o.curation, report.params.checks);
    synil::recordUnreadable(c, in.unreadable);
    record = synil::curationJson(c, o.input, o.doctor, o.curation);
    long dropped = 0, trimmed = 0;
    for (const synil::CurationEntry& e : c.entries) {
      dropped += e.action == "dropped" ? 1 : 0;
      trimmed += e.action == "trimmed" ? 1 : 0;
    }
    std::cout << "synil_convert: curated: " << dropped << " episode(s) dropped, " << trimmed
              << " trimmed, " << c.data.episodes.size() << " kept\n";
    d = std::move(c.data);
  }
  if (o.to == "bags") {
    synil::writeSynilBags(o.output, d, synil::parseBagCompression(o.compression));
  } else if (o.to == "robomimic") {
    synil::writeRobomimicHdf5(o.output, d);
  } else if (o.to == "d4rl") {
    synil::writeD4rlHdf5(o.output, d);
  } else {
    writeDemonstrationCsv(o.output, d);
  }
  if (!record.empty()) {
    synil::writeTextAtomically(curationRecordPath(o), record);
    std::cout << "synil_convert: curation record " << curationRecordPath(o) << "\n";
  }
  std::cout << "synil_convert: " << summary(d) << "\n";
  std::cout << "synil_convert: wrote " << o.output << " (" << o.to << ")\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool(
      [&]() -> int {
        const Options o = parseOptions(argc, argv);
        return o.reindex.empty() ? convert(o) : reindex(o);
      },
      {"synil_convert: ", "synil_convert: internal error: "});
}
