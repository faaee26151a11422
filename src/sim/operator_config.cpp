// YAML loader for the scripted operators' motor parameters (config/operators.yaml).
#include <yaml-cpp/yaml.h>

#include "synil/demonstrator.h"
#include "synil/errors.h"

namespace synil {
namespace {

template <typename T>
void read(const YAML::Node& node, const std::string& file, const std::string& op, const char* key,
          T& out, double lo, double hi) {
  const YAML::Node v = node[key];
  if (!v) throw InputError(file + ": operator '" + op + "' lacks '" + key + "'");
  try {
    out = v.as<T>();
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": operator '" + op + "' field '" + key + "' is not a number");
  }
  if (static_cast<double>(out) < lo || static_cast<double>(out) > hi) {
    throw InputError(file + ": operator '" + op + "' field '" + key +
                     "' = " + std::to_string(static_cast<double>(out)) + " outside [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

}  // namespace

const std::vector<std::string>& operatorNames() {
  static const std::vector<std::string> names = {"better_operator_1", "better_operator_2",
                                                 "okay_operator_1",   "okay_operator_2",
                                                 "worse_operator_1",  "worse_operator_2"};
  return names;
}

std::vector<OperatorParams> loadOperatorParams(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError("cannot read operator config '" + path + "': " + e.what());
  }
  const YAML::Node ops = root["operators"];
  if (!ops || !ops.IsMap()) throw InputError(path + ": needs a top-level 'operators:' map");
  std::vector<OperatorParams> all;
  for (const auto& kv : ops) {
    OperatorParams p;
    p.name = kv.first.as<std::string>();
    const YAML::Node& n = kv.second;
    if (!n["tier"]) throw InputError(path + ": operator '" + p.name + "' lacks 'tier'");
    p.tier = n["tier"].as<std::string>();
    if (p.tier != "better" && p.tier != "okay" && p.tier != "worse") {
      throw InputError(path + ": operator '" + p.name + "' tier '" + p.tier +
                       "' is not better, okay or worse");
    }
    read(n, path, p.name, "seed_offset", p.seed_offset, 0, 4294967295.0);
    read(n, path, p.name, "peak_speed", p.peak_speed, 0.05, 1.0);
    read(n, path, p.name, "submovements", p.submovements, 1, 10);
    read(n, path, p.name, "pause_min", p.pause_min, 0, 100);
    read(n, path, p.name, "pause_max", p.pause_max, p.pause_min, 100);
    read(n, path, p.name, "hesitation_prob", p.hesitation_prob, 0, 1);
    read(n, path, p.name, "hesitation_min", p.hesitation_min, 0, 100);
    read(n, path, p.name, "hesitation_max", p.hesitation_max, p.hesitation_min, 100);
    read(n, path, p.name, "tremor_amplitude", p.tremor_amplitude, 0, 0.02);
    read(n, path, p.name, "tremor_freq_hz", p.tremor_freq_hz, 0.1, 9.9);  // below Nyquist
    read(n, path, p.name, "tremor_bandwidth_hz", p.tremor_bandwidth_hz, 0.1, 10);
    read(n, path, p.name, "rot_tremor", p.rot_tremor, 0, 0.2);
    read(n, path, p.name, "overshoot", p.overshoot, 0, 0.5);
    read(n, path, p.name, "curvature", p.curvature, 0, 0.5);
    read(n, path, p.name, "aim_error", p.aim_error, 0, 0.02);
    read(n, path, p.name, "grasp_fail_prob", p.grasp_fail_prob, 0, 1);
    read(n, path, p.name, "max_failed_grasps", p.max_failed_grasps, 0, 5);
    read(n, path, p.name, "grip_close_steps", p.grip_close_steps, 2, 40);
    read(n, path, p.name, "release_steps", p.release_steps, 1, 40);
    all.push_back(p);
  }
  return all;
}

const OperatorParams& findOperator(const std::vector<OperatorParams>& all,
                                   const std::string& name) {
  std::string known;
  for (const auto& p : all) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw InputError("unknown operator '" + name + "' (known: " + known + ")");
}

}  // namespace synil
