// Pieces both results tables (the arm's and the D4RL one) are written from.
#pragma once

#include <string>
#include <vector>

#include "synil/pipeline/plan_method.h"

namespace synil {

struct MeanStd {
  double mean = 0.0, std = 0.0;
};
// Population std over seeds (ddof 0), as synil_evaluate and the paper's ± report it.
MeanStd meanStd(const std::vector<double>& v);
// printf of two doubles into a table cell.
std::string format(const char* pattern, double a, double b);
// "host, CPU model, N cores": where a table's times were measured.
std::string machineDescription();
// "YYYY-MM-DD HH:MM UTC" now.
std::string utcNow();
// "## Stages": each stage's wall seconds from its stamp ("—" without one) and their sum.
std::string stagesSection(const std::string& stampDir, const std::vector<std::string>& stageIds,
                          int jobs);
// "**Controls**": each control row among `methods` and what it shares with its treatment; ""
// when there is none.
std::string controlsSection(const std::vector<PlanMethod>& methods);
// RUN_DIR/table.md; std::runtime_error naming it if it cannot be written.
void writeTableFile(const std::string& runDir, const std::string& text);

}  // namespace synil
