// The curation rows of a plan (pipeline.curation, docs/curation.md): BC trained on the episodes
// synil_curate keeps by a ranking at a keep fraction, beside the BC row on all of them. Their
// stages: one "curate" per dataset, ranking and fraction (the kept bags or D4RL file), the
// kept-label curve of every ranking against the oracle label (synil_validate), and the gaps of
// each row to BC and to duration-curation (scripts/method_gaps.py, Holm-corrected per fraction).
// A ranking by a peer scorer that trains a model (docs/peer_scorers.md) adds one synil_peer_scores
// stage per dataset and scorer group, whose CSV the curate stages read as a file: ranking; a
// file: ranking's bytes are in its curate stages' keys.
// The arm (pipeline_plan.cpp) has one dataset and the oracle label "tier"; D4RL (d4rl_plan.cpp)
// one per robot and kind, and "return".
#pragma once

#include <string>
#include <vector>

#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/plan_method.h"
#include "synil/pipeline/stage_builders.h"
#include "synil/pipeline/task_scheduler.h"

namespace synil {

// The oracle label of the arm's demos: the operator tier (worse 1, okay 2, better 3).
inline constexpr const char* kArmOracleLabel = "tier";

// One BC row per fraction and ranking, fractions outer (the profile's order is the scheduler's):
// id "bc_kept<percent>_<ranking id>", e.g. bc_kept33_mean_xi, bc_kept67_random1.
std::vector<PlanMethod> curationMethods(const CurationProfile& curation);
// "mean_xi", "random:1" -> "random1", "label:tier" -> "oracle_tier", "file:d/my_scores.csv" ->
// "file_my_scores": file-name safe.
std::string curationRankingId(const std::string& ranking);
// "mean ξ", "random (draw 1)", "operator tier (oracle)": a table's words for a ranking.
std::string curationRankingLabel(const std::string& ranking);
// "2/3", "1/3", "1/2", else "40 %".
std::string keepFractionText(double fraction);

// Where a dataset's curation files go. The arm (dataset "", kept bags in a directory):
// curated/<row>/, curated/<row>.csv, curation/. A D4RL dataset (kept rows in a new file):
// curated/<dataset>/<row>.hdf5, curated/<dataset>/<row>.csv, curation/<dataset>/.
struct CurationLayout {
  std::string runDir;
  std::string dataset = "";
  std::string keptSuffix = "";  // ".hdf5" where synil_curate writes a file
  std::string kept(const std::string& rowId) const { return stem(rowId) + keptSuffix; }
  std::string list(const std::string& rowId) const { return stem(rowId) + ".csv"; }
  std::string validateDir() const {
    return runDir + "/curation" + (dataset.empty() ? "" : "/" + dataset);
  }
  std::string gaps(double fraction) const;  // curation/gaps_kept<percent>.md, every dataset's
  // synil_peer_scores' CSV of a scorer: curated/peer_scores/[<dataset>/]<scorer>.csv.
  std::string peerScores(const std::string& scorer) const {
    return runDir + "/curated/peer_scores/" + (dataset.empty() ? "" : dataset + "/") + scorer +
           ".csv";
  }

 private:
  std::string stem(const std::string& rowId) const {
    return runDir + "/curated/" + (dataset.empty() ? "" : dataset + "/") + rowId;
  }
};

// The synil_peer_scores stage a ranking's scores come from: "peer_scores_mutual_information" for
// mutual_information, "peer_scores_bc_ensemble" for compatibility, bc_loss and action_std (one
// ensemble gives all three), with the dataset's suffix; "" for a ranking that trains nothing.
std::string peerScoresTaskId(const StageDataset& data, const std::string& ranking);
// One synil_peer_scores stage per scorer group the rows of `rows` rank by, on `data`, seeded
// with curation.peerSeed (the ensemble with its peerFolds and peerBcSteps): the CSVs
// files.peerScores(scorer) that their curate stages read. Empty when no row needs one.
std::vector<PipelineTask> curationPeerStages(const PipelineProfile& profile,
                                             const PipelineLayout& layout,
                                             const CurationLayout& files, const StageDataset& data,
                                             const std::vector<PlanMethod>& rows, double episodes);

// The stage that makes a row's training data on `data`: "curate_<row id>" (+ "_<dataset>").
std::string curateTaskId(const StageDataset& data, const PlanMethod& row);
// synil_curate --input DATA --ranking R --keep-fraction F --output KEPT on `data` with its
// synergy parameters and statistics (and its reward model for the ssrr_* rankings). A trained
// peer's row ranks by file:<its peer stage's CSV> and waits for that stage; a file: row reads the
// profile's file (curationRankingFile) and keys on its bytes (InputError naming it if it cannot
// be read). `episodes` (about how many the data has) sizes the time estimate only.
PipelineTask curateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                         const CurationLayout& files, const StageDataset& data,
                         const PlanMethod& row, double episodes);
// A row's training data: `data` read from what its curate stage kept (the statistics, scores and
// reward model stay the full data's, so only the episodes differ from BC's).
StageDataset curatedData(const CurationLayout& files, const StageDataset& data,
                         const PlanMethod& row);

// synil_validate with the oracle label (the arm's kArmOracleLabel, D4RL's "return") over the
// full data: every ranking's kept-label curve with its band, the length-controlled statistics,
// validate.md and kept_label_curves.png in files.validateDir().
PipelineTask curationValidateStage(const PipelineProfile& profile, const PipelineLayout& layout,
                                   const CurationLayout& files, const StageDataset& data,
                                   const std::string& label, double episodes);

// Per fraction: scripts/method_gaps.py over the run's evaluations, the rows at that fraction
// against BC and against duration-curation at the same fraction (when the profile has it), on
// every dataset of `datasetNames` ({""}: the arm's one); one Holm family per fraction.
std::vector<PipelineTask> curationGapStages(const PipelineProfile& profile,
                                            const PipelineLayout& layout,
                                            const std::vector<PlanMethod>& rows,
                                            const std::vector<std::string>& datasetNames,
                                            const std::vector<std::string>& evalIds);

// The gap tables of table.md, one per fraction (empty without curation rows).
std::string curationGapSection(const PipelineProfile& profile, const PipelineLayout& layout);
// The arm table.md's curation section: the gap tables and the kept-`label` curves of
// synil_validate (empty without curation rows).
std::string curationTableSection(const PipelineProfile& profile, const PipelineLayout& layout,
                                 const std::string& label);

}  // namespace synil
