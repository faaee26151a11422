#include "curation_stages.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "stage_key.h"
#include "synil/core/errors.h"
#include "synil/eval/curation.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

// Rough costs on one core, for the ETA only (the scheduler rescales them).
constexpr double kCurateSecondsPerDemo = 0.02;
constexpr double kValidateSecondsPerDemo = 0.2;   // 2000 bootstrap resamples of every ranking
constexpr double kDemInfSecondsPerDemo = 0.2;     // two VAEs (early-stopped) and the KSG batches
constexpr double kEnsembleSecondsPerStep = 0.05;  // 5 members of 2 x 512, batch 256

// The scorers one synil_peer_scores run writes, and its stage's stem: DemInf's mutual
// information on its own, the three BC-ensemble scores from one ensemble.
struct PeerGroup {
  std::string stem;
  std::vector<std::string> scorers;
};
const std::vector<PeerGroup>& peerGroups() {
  static const std::vector<PeerGroup> groups{
      {"mutual_information", {"mutual_information"}},
      {"bc_ensemble", {"compatibility", "bc_loss", "action_std"}}};
  return groups;
}
const PeerGroup* peerGroupOf(const std::string& ranking) {
  for (const PeerGroup& group : peerGroups())
    for (const std::string& scorer : group.scorers)
      if (scorer == ranking) return &group;
  return nullptr;
}
bool isFileRanking(const std::string& ranking) { return ranking.rfind("file:", 0) == 0; }

long percentOf(double fraction) { return std::lround(100.0 * fraction); }

}  // namespace

std::string curationRankingLabel(const std::string& ranking) {
  if (ranking == "mean_xi") return "mean ξ";
  if (ranking == "doctor_score") return "synil_doctor's score";
  if (ranking == "ssrr_reward_sum") return "SSRR episode sum";
  if (ranking == "duration") return "duration (shorter first)";
  if (ranking == kDurationLongerFirst) return "duration (longer first)";
  if (ranking == "sparc") return "SPARC (smoothness)";
  if (ranking == "mutual_information") return "DemInf mutual information";
  if (ranking == "compatibility") return "compatibility (BC ensemble)";
  if (ranking == "bc_loss") return "BC loss (BC ensemble)";
  if (ranking == "action_std") return "action std (BC ensemble)";
  if (isFileRanking(ranking)) return "scores of " + fs::path(ranking.substr(5)).filename().string();
  if (ranking.rfind("random:", 0) == 0) return "random (draw " + ranking.substr(7) + ")";
  if (ranking == "label:tier") return "operator tier (oracle)";
  if (ranking == "label:return") return "episode return (oracle)";
  return ranking;
}

namespace {

bool usesRewardModel(const std::string& ranking) { return ranking.rfind("ssrr_", 0) == 0; }

std::string readOrEmpty(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string curationRankingId(const std::string& ranking) {
  if (ranking.rfind("label:", 0) == 0) return "oracle_" + ranking.substr(6);
  const std::string text =
      isFileRanking(ranking) ? "file_" + fs::path(ranking.substr(5)).stem().string() : ranking;
  std::string id;
  for (char c : text)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') id += c;
  return id;
}

std::string keepFractionText(double fraction) {
  if (std::fabs(fraction - 2.0 / 3.0) < 0.005) return "2/3";
  if (std::fabs(fraction - 1.0 / 3.0) < 0.005) return "1/3";
  if (std::fabs(fraction - 0.5) < 0.005) return "1/2";
  return std::to_string(percentOf(fraction)) + " %";
}

std::vector<PlanMethod> curationMethods(const CurationProfile& curation) {
  std::vector<PlanMethod> rows;
  for (double fraction : curation.fractions)
    for (const std::string& ranking : curation.rankings) {
      PlanMethod row;
      row.id = "bc_kept" + std::to_string(percentOf(fraction)) + "_" + curationRankingId(ranking);
      row.label = "BC, kept " + keepFractionText(fraction) + " by " + curationRankingLabel(ranking);
      row.algo = "bc";
      row.curateRanking = ranking;
      row.keepFraction = fraction;
      rows.push_back(row);
    }
  return rows;
}

std::string CurationLayout::gaps(double fraction) const {
  return validateDir() + "/gaps_kept" + std::to_string(percentOf(fraction)) + ".md";
}

std::string curateTaskId(const StageDataset& data, const PlanMethod& row) {
  return data.id("curate_" + row.id);
}

std::string peerScoresTaskId(const StageDataset& data, const std::string& ranking) {
  const PeerGroup* group = peerGroupOf(ranking);
  return group ? data.id("peer_scores_" + group->stem) : "";
}

std::vector<PipelineTask> curationPeerStages(const PipelineProfile& profile,
                                             const PipelineLayout& layout,
                                             const CurationLayout& files, const StageDataset& data,
                                             const std::vector<PlanMethod>& rows, double episodes) {
  const CurationProfile& c = profile.curation;
  std::vector<PipelineTask> stages;
  for (const PeerGroup& group : peerGroups()) {
    const bool wanted = std::any_of(rows.begin(), rows.end(), [&](const PlanMethod& row) {
      return row.curated() && peerGroupOf(row.curateRanking) == &group;
    });
    if (!wanted) continue;
    std::string scorers;
    for (const std::string& scorer : group.scorers)
      scorers += (scorers.empty() ? "" : ",") + scorer;
    // Every scorer of the group, whichever the profile names: one training gives them all.
    const bool ensemble = group.scorers.size() > 1;
    PipelineTask peer;
    peer.id = data.id("peer_scores_" + group.stem);
    peer.description = data.describe(
        ensemble ? "compatibility, BC loss and action std of a BC ensemble per fold "
                   "(synil_peer_scores)"
                 : "DemInf's mutual information of every episode (synil_peer_scores)");
    peer.command = {layout.binDir + "/synil_peer_scores",
                    "--input",
                    data.input,
                    "--scorer",
                    scorers,
                    "--output",
                    files.peerScores(ensemble ? "{scorer}" : group.stem),
                    "--seed",
                    std::to_string(c.peerSeed)};
    peer.keyText = "peer_scores " + scorers + " seed " + std::to_string(c.peerSeed);
    if (ensemble) {
      append(peer.command,
             {"--folds", std::to_string(c.peerFolds), "--bc-steps", std::to_string(c.peerBcSteps)});
      peer.keyText +=
          " folds " + std::to_string(c.peerFolds) + " bc_steps " + std::to_string(c.peerBcSteps);
    }
    for (const std::string& scorer : group.scorers)
      peer.outputs.push_back(files.peerScores(scorer));
    peer.deps = {data.sourceId};
    peer.estimatedSeconds =
        ensemble ? 2.0 + kEnsembleSecondsPerStep * c.peerFolds * static_cast<double>(c.peerBcSteps)
                 : 30.0 + kDemInfSecondsPerDemo * episodes;
    createsOutputDirs(peer);
    stages.push_back(std::move(peer));
  }
  return stages;
}

PipelineTask curateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                         const CurationLayout& files, const StageDataset& data,
                         const PlanMethod& row, double episodes) {
  const std::string kept = files.kept(row.id), list = files.list(row.id);
  // A trained peer's scores come from its synil_peer_scores stage; a file from the profile.
  const std::string peerStage = peerScoresTaskId(data, row.curateRanking);
  const bool file = isFileRanking(row.curateRanking);
  const std::string scoresFile = !peerStage.empty() ? files.peerScores(row.curateRanking)
                                 : file ? curationRankingFile(profile.curation, row.curateRanking)
                                        : "";
  const std::string ranking = scoresFile.empty() ? row.curateRanking : "file:" + scoresFile;
  PipelineTask curate;
  curate.id = curateTaskId(data, row);
  curate.description =
      data.describe(std::string(data.name.empty() ? "the demos " : "the episodes ") + row.label +
                    " trains on (synil_curate)");
  curate.command = {layout.binDir + "/synil_curate",
                    "--input",
                    data.input,
                    "--ranking",
                    ranking,
                    "--keep-fraction",
                    exactNumber(row.keepFraction),
                    "--output",
                    kept,
                    "--list",
                    list,
                    "--stats-in",
                    data.stats};
  append(curate.command, data.synergyArgs);
  curate.deps = {data.sourceId, data.id("score")};
  append(curate.deps, data.paramDeps);
  curate.keyText =
      profile.synergyText + "curate " + row.curateRanking + " " + exactNumber(row.keepFraction);
  // SPARC's spectrum is in Hz: the data's own rate (the benchmark's, set where it is planned).
  if (row.curateRanking == "sparc") {
    if (!(data.rateHz > 0.0))
      throw std::logic_error("curateStage: " + curate.id +
                             " ranks by sparc on data of no known rate");
    append(curate.command, {"--rate", exactNumber(data.rateHz)});
    curate.keyText += " rate " + exactNumber(data.rateHz);
  }
  if (!peerStage.empty()) curate.deps.push_back(peerStage);
  // The file's bytes, so that an edited file re-runs the row (its path may move freely).
  if (file) {
    std::ifstream in(scoresFile, std::ios::binary);
    if (!in)
      throw InputError(curate.id + ": ranking '" + row.curateRanking + "' reads " + scoresFile +
                       ", which cannot be read");
    std::ostringstream bytes;
    bytes << in.rdbuf();
    char hash[24];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(bytes.str())));
    curate.keyText += std::string(" file ") + hash;
  }
  if (usesRewardModel(row.curateRanking)) {
    append(curate.command, {"--reward-model", data.reward});
    curate.deps.push_back(data.id("reward"));
    curate.keyText += profile.rewardText;
  }
  curate.outputs = {kept, list};
  // synil_curate never overwrites: a re-run starts from an empty directory (or no file).
  curate.prepare = [kept, list] {
    fs::remove_all(kept);
    fs::remove(list);
    fs::create_directories(fs::path(kept).parent_path());
  };
  curate.estimatedSeconds = 1.0 + kCurateSecondsPerDemo * episodes;
  return curate;
}

StageDataset curatedData(const CurationLayout& files, const StageDataset& data,
                         const PlanMethod& row) {
  StageDataset kept = data;
  kept.input = files.kept(row.id);
  kept.sourceId = curateTaskId(data, row);
  return kept;
}

PipelineTask curationValidateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                                   const CurationLayout& files, const StageDataset& data,
                                   const std::string& label, double episodes) {
  const std::string dir = files.validateDir();
  PipelineTask validate;
  validate.id = data.id("validate_curation");
  validate.description =
      data.describe("kept-" + label + " curve of every ranking (synil_validate)");
  validate.command = {layout.binDir + "/synil_validate",
                      "--input",
                      data.input,
                      "--label-from",
                      label,
                      "--reward-model",
                      data.reward,
                      "--stats-in",
                      data.stats,
                      "--out-dir",
                      dir,
                      "--quiet"};
  append(validate.command, data.synergyArgs);
  // The plot is drawn when matplotlib is there; the report does not need it.
  validate.outputs = {dir + "/validate.md", dir + "/validate.json"};
  validate.deps = {data.sourceId, data.id("score"), data.id("reward")};
  append(validate.deps, data.paramDeps);
  validate.keyText = profile.synergyText + profile.rewardText + "validate " + label;
  validate.estimatedSeconds = 2.0 + kValidateSecondsPerDemo * episodes;
  createsOutputDirs(validate);
  return validate;
}

std::vector<PipelineTask> curationGapStages(const PipelineProfile& profile,
                                            const PipelineLayout& layout,
                                            const std::vector<PlanMethod>& rows,
                                            const std::vector<std::string>& datasetNames,
                                            const std::vector<std::string>& evalIds) {
  const CurationLayout files{layout.runDir};
  const std::set<std::string> planned(evalIds.begin(), evalIds.end());
  std::vector<PipelineTask> stages;
  for (double fraction : profile.curation.fractions) {
    std::vector<std::string> ids{"bc"};
    std::string methods, duration;
    for (const PlanMethod& row : rows)
      if (row.curated() && percentOf(row.keepFraction) == percentOf(fraction)) {
        methods += (methods.empty() ? "" : ",") + row.id;
        ids.push_back(row.id);
        if (row.curateRanking == "duration") duration = row.id;
      }
    // The evaluations of these rows that the plan has, in its order.
    std::set<std::string> wanted;
    for (const std::string& name : datasetNames) {
      StageDataset data;
      data.name = name;
      for (const std::string& id : ids)
        for (uint64_t seed : profile.seeds) wanted.insert(data.runId("eval", id, seed));
    }
    std::vector<std::string> deps;
    for (const std::string& evalId : evalIds)
      if (wanted.count(evalId)) deps.push_back(evalId);
    const std::string out = files.gaps(fraction);
    stages.push_back(
        plotStage(layout, "gaps_kept" + std::to_string(percentOf(fraction)),
                  "gaps of the kept-" + keepFractionText(fraction) + " rows to BC and to duration",
                  "method_gaps.py",
                  {layout.runDir, "--methods", methods, "--against",
                   duration.empty() ? std::string("bc") : "bc," + duration, "--out", out},
                  {out}, deps, 2.0));
    createsOutputDirs(stages.back());
  }
  return stages;
}

std::string curationGapSection(const PipelineProfile& profile, const PipelineLayout& layout) {
  const CurationLayout files{layout.runDir};
  std::ostringstream md;
  for (double fraction : profile.curation.fractions) {
    md << "### Kept " << keepFractionText(fraction) << "\n\n";
    const std::string gaps = readOrEmpty(files.gaps(fraction));
    md << (gaps.empty() ? "(no gap table: " + files.gaps(fraction) + " missing)\n" : gaps) << "\n";
  }
  return md.str();
}

std::string curationTableSection(const PipelineProfile& profile, const PipelineLayout& layout,
                                 const std::string& label) {
  if (profile.curation.rankings.empty()) return "";
  const CurationLayout files{layout.runDir};
  std::ostringstream md;
  md << "## Curation: BC on the kept demonstrations\n\n"
     << "Each curation row trains BC (the BC row's budget, seeds and evaluation scenes) on the "
        "demos `synil_curate` keeps by its ranking (`curated/<row>/`, the list beside it); the "
        "normalisation statistics stay the full data's, so only the episodes differ from BC's. "
        "Their success rates are in the table above. Gaps: the row's mean minus the other's, "
        "Welch 95 % interval over the seeds, Holm-adjusted p over each table "
        "(`scripts/method_gaps.py`).\n\n"
     << curationGapSection(profile, layout);
  md << "### Kept-" << label << " curve of every ranking (synil_validate)\n\n"
     << "Plot: `curation/kept_label_curves.png`; full report: `curation/validate.md`.\n\n";
  const std::string validate = readOrEmpty(files.validateDir() + "/validate.md");
  // Its own headings one level down, under this section.
  std::istringstream lines(validate);
  std::string line;
  while (std::getline(lines, line)) md << (line.rfind("#", 0) == 0 ? "##" : "") << line << "\n";
  return md.str() + "\n";
}

}  // namespace synil
