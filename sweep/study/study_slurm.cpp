// The study's "slurm" block: its keys, and the form of each value.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <regex>

#include "study/slurm_options.h"
#include "study/study.h"

namespace wetsweep {

long long slurm_time_seconds(const std::string& t) {
  // At most 6 digits a field: no value can overflow the sum below (std::stoll would throw).
  static const std::regex kTime(kSlurmTimePattern);
  std::smatch m;
  if (!std::regex_match(t, m, kTime)) return -1;
  auto num = [&](int i) { return m[i].matched ? std::stoll(m[i].str()) : 0LL; };
  const int parts = 1 + m[3].matched + m[4].matched;
  if (m[1].matched) {  // D-H, D-H:M, D-H:M:S
    return num(1) * 86400 + num(2) * 3600 + num(3) * 60 + num(4);
  }
  if (parts == 1) return num(2) * 60;           // M
  if (parts == 2) return num(2) * 60 + num(3);  // M:S
  return num(2) * 3600 + num(3) * 60 + num(4);  // H:M:S
}

namespace {

// slurm.pack: {"cpus": K, "nodes": M, "allocations": A, "idle_seconds": S, "late_runs": ...}.
template <class Fail>
SlurmPack read_pack(const nlohmann::json& p, const Fail& fail) {
  if (!p.is_object()) fail("pack", "wrong type (allowed: object)");
  static const std::vector<std::string> kKeys = {"cpus", "nodes", "allocations", "idle_seconds",
                                                 "late_runs"};
  for (const auto& [k, v] : p.items()) {
    if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) {
      fail("pack." + k, unknown_key(k, kKeys));
    }
  }
  auto integer = [&](const char* key, int lo, int hi, int fallback) {
    if (!p.contains(key)) return fallback;
    const auto& v = p[key];
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi) {
      fail(std::string("pack.") + key,
           fmt::format("got {}; allowed: an integer from {} to {}", show_value(v), lo, hi));
    }
    return v.get<int>();
  };
  if (!p.contains("cpus")) fail("pack.cpus", "required: the CPUs of each pilot (one per node)");
  SlurmPack pack;
  pack.cpus = integer("cpus", 1, kPackCpusMax, 0);
  pack.nodes = integer("nodes", 1, kPackNodesMax, 1);
  pack.allocations = integer("allocations", 1, kPackAllocationsMax, 1);
  pack.idle_seconds = integer("idle_seconds", 0, 86400, pack.idle_seconds);
  if (p.contains("late_runs")) {
    const auto& v = p["late_runs"];
    if (!v.is_string() || (v != "wait" && v != "start")) {
      fail("pack.late_runs",
           fmt::format("got {}; allowed: \"wait\" (leave a run that would not end before the "
                       "warning for the next allocation) or \"start\" (start it; it checkpoints "
                       "at the warning)",
                       show_value(v)));
    }
    pack.start_late = v == "start";
  }
  return pack;
}

}  // namespace

SlurmOptions read_slurm_options(const nlohmann::json& b, const std::string& file) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw StudyError(
        fmt::format("study {}: slurm{}{}: {}", file, key.empty() ? "" : ".", key, why));
  };
  if (!b.is_object()) fail("", "wrong type (allowed: object)");
  static const std::vector<std::string> kKeys = {
      "partition", "account", "qos", "time", "memory", "signal_seconds", "throttle", "extra",
      "pack"};
  for (const auto& [k, v] : b.items()) {
    if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) {
      fail(k, unknown_key(k, kKeys));
    }
  }
  // A name Slurm accepts, and nothing that could end the #SBATCH line.
  static const std::regex kName(kSlurmNamePattern);
  auto name = [&](const char* key) -> std::string {
    if (!b.contains(key)) return "";
    const auto& v = b[key];
    if (!v.is_string() || !std::regex_match(v.get<std::string>(), kName)) {
      fail(key, fmt::format("got {}; allowed: a name of letters, digits, '_', '.', '+', '-'",
                            show_value(v)));
    }
    return v.get<std::string>();
  };
  SlurmOptions o;
  o.partition = name("partition");
  o.account = name("account");
  o.qos = name("qos");
  if (b.contains("time")) {
    const auto& v = b["time"];
    if (!v.is_string() || slurm_time_seconds(v.get<std::string>()) <= 0) {
      fail("time", fmt::format("got {}; allowed: a Slurm time limit such as \"30\" (minutes), "
                               "\"12:00:00\" or \"2-00:00:00\"",
                               show_value(v)));
    }
    o.time_limit = v.get<std::string>();
  }
  if (b.contains("memory")) {
    static const std::regex kMemory(kSlurmMemoryPattern);
    const auto& v = b["memory"];
    if (!v.is_string() || !std::regex_match(v.get<std::string>(), kMemory)) {
      fail("memory",
           fmt::format("got {}; allowed: a size such as \"4G\" or \"4000M\"", show_value(v)));
    }
    o.memory = v.get<std::string>();
  }
  if (b.contains("signal_seconds")) {
    const auto& v = b["signal_seconds"];
    if (!v.is_number_integer() || v.get<long long>() < kSignalSecondsMin ||
        v.get<long long>() > kSignalSecondsMax) {
      fail("signal_seconds", fmt::format("got {}; allowed: an integer from {} to {} (Slurm's "
                                         "limit)",
                                         show_value(v), kSignalSecondsMin, kSignalSecondsMax));
    }
    o.signal_seconds = v.get<int>();
  }
  // The warning must come inside the allocation, with time left to write the checkpoint.
  if (o.signal_seconds >= slurm_time_seconds(o.time_limit)) {
    fail("signal_seconds",
         fmt::format("{} s is not below the time limit {} ({} s)", o.signal_seconds, o.time_limit,
                     slurm_time_seconds(o.time_limit)));
  }
  if (b.contains("throttle")) {
    const auto& v = b["throttle"];
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > kThrottleMax) {
      fail("throttle", fmt::format("got {}; allowed: an integer from 1 to {} (tasks at once)",
                                   show_value(v), kThrottleMax));
    }
    o.throttle = v.get<int>();
  }
  if (b.contains("extra")) {
    static const std::regex kOption(kSbatchOptionPattern);
    const auto& v = b["extra"];
    if (!v.is_array()) fail("extra", "wrong type (allowed: a list of sbatch options)");
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string() || !std::regex_match(v[i].get<std::string>(), kOption)) {
        fail(fmt::format("extra[{}]", i),
             fmt::format("got {}; allowed: one sbatch option \"--name\" or \"--name=value\" "
                         "(no spaces, quotes or line breaks)",
                         show_value(v[i])));
      }
      o.extra.push_back(v[i]);
    }
  }
  if (b.contains("pack") && !b["pack"].is_null()) o.pack = read_pack(b["pack"], fail);
  return o;
}

}  // namespace wetsweep
