#include "table_text.h"

#include "synil/pipeline/task_scheduler.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace synil {

MeanStd meanStd(const std::vector<double>& v) {
  MeanStd m;
  if (v.empty()) return m;
  for (double x : v) m.mean += x;
  m.mean /= v.size();
  for (double x : v) m.std += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(m.std / v.size());
  return m;
}

std::string format(const char* pattern, double a, double b) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

std::string machineDescription() {
  std::string model = "unknown CPU";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  char host[256] = "unknown host";
  gethostname(host, sizeof host - 1);
  return std::string(host) + ", " + model + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " cores";
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char when[40];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return when;
}

std::string stagesSection(const std::string& stampDir, const std::vector<std::string>& stageIds,
                          int jobs) {
  std::string md = "## Stages\n\n| stage | wall s |\n|---|---|\n";
  double total = 0.0;
  for (const std::string& id : stageIds) {
    const double seconds = stampSeconds(stampDir, id);
    total += seconds;
    char row[160];
    if (seconds > 0.0)
      std::snprintf(row, sizeof row, "| %s | %.1f |\n", id.c_str(), seconds);
    else
      std::snprintf(row, sizeof row, "| %s | — |\n", id.c_str());
    md += row;
  }
  return md + format("| sum (stages ran up to %.0f side by side) | %.1f |\n", jobs, total);
}

std::string controlsSection(const std::vector<PlanMethod>& methods) {
  std::string text;
  for (const PlanMethod& m : methods)
    if (!m.control.empty()) text += "- " + m.label + ": " + m.control + ".\n";
  return text.empty() ? text
                      : "**Controls** (each differs from SynIL in one thing):\n\n" + text + "\n";
}

void writeTableFile(const std::string& runDir, const std::string& text) {
  const std::string path = runDir + "/table.md";
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace synil
