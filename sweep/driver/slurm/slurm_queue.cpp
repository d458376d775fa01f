#include "driver/slurm/slurm_queue.h"

#include <fmt/format.h>
#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <climits>

#include <fstream>
#include <regex>
#include <sstream>

#include "common/child_process.h"
#include "driver/executor.h"

namespace wetsweep {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// "75:0" -> code 75, signal 0; junk reads as 0:0.
void read_exit_code(const std::string& v, JobEnd& e) {
  const auto colon = v.find(':');
  try {
    e.exit_code = std::stoi(v.substr(0, colon));
    if (colon != std::string::npos) e.signal = std::stoi(v.substr(colon + 1));
  } catch (const std::exception&) {
    e.exit_code = e.signal = 0;
  }
}

bool still_queued(const std::string& state) {
  return state.empty() || state == "PENDING" || state == "RUNNING" || state == "COMPLETING" ||
         state == "CONFIGURING" || state == "REQUEUED" || state == "RESIZING" ||
         state == "SUSPENDED" || state == "REQUEUE_HOLD" || state == "REQUEUE_FED";
}

// squeue -u takes a name or a uid; the uid needs no lookup.
std::string user_id() { return std::to_string(::getuid()); }

}  // namespace

std::map<std::string, QueuedTask> parse_squeue(const std::string& text) {
  std::map<std::string, QueuedTask> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(trim(line), '|');
    if (f.size() < 3 || f[0].empty()) continue;
    out[f[0]] = {f[1], f[2]};
  }
  return out;
}

std::map<std::string, JobEnd> parse_job_records(const std::string& text,
                                                const std::string& source) {
  std::map<std::string, JobEnd> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::map<std::string, std::string> kv;
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      const auto eq = w.find('=');
      if (eq != std::string::npos) kv.emplace(w.substr(0, eq), w.substr(eq + 1));
    }
    if (!kv.contains("JobId") || !kv.contains("JobState")) continue;
    JobEnd e;
    e.state = kv["JobState"];
    e.source = source;
    if (still_queued(e.state)) continue;
    read_exit_code(kv["ExitCode"], e);
    const std::string& task = kv["ArrayTaskId"];
    const bool in_array = kv.contains("ArrayJobId") && !task.empty() &&
                          task.find_first_not_of("0123456789") == std::string::npos;
    out[in_array ? kv["ArrayJobId"] + "_" + task : kv["JobId"]] = e;
  }
  return out;
}

std::map<std::string, JobEnd> parse_sacct(const std::string& text) {
  std::map<std::string, JobEnd> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = split(trim(line), '|');
    if (f.size() < 3 || f[0].empty()) continue;
    JobEnd e;
    e.state = f[1].substr(0, f[1].find(' '));  // "CANCELLED by 0"
    e.source = "sacct";
    if (still_queued(e.state)) continue;
    read_exit_code(f[2], e);
    out[f[0]] = e;
  }
  return out;
}

std::optional<std::string> config_value(const std::string& config_text, const std::string& key) {
  std::istringstream in(config_text);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos || trim(line.substr(0, eq)) != key) continue;
    return trim(line.substr(eq + 1));
  }
  return std::nullopt;
}

bool ended_by_cluster(const std::string& state) {
  for (const char* s :
       {"CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL", "DEADLINE"}) {
    if (state == s) return true;
  }
  return false;
}

SbatchRefusal classify_sbatch_refusal(const std::string& text, bool user_has_queued_jobs) {
  std::string lower = text;  // Slurm's reason words come in either case ("QOSMaxSubmit...")
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto has = [&](const char* what) { return lower.find(what) != std::string::npos; };
  // The reason sbatch prints on the line before "Job violates accounting/QOS policy".
  if (has("wallduration") || has("maxtres") || has("mintres")) {
    return {false, "the job's own size or time breaks a limit (it would be refused again)"};
  }
  if (has("qosmaxsubmitjob")) return {true, "the QOS's job limit (MaxSubmitJobsPerUser)"};
  if (has("maxsubmitjob")) return {true, "the per-user job limit (MaxSubmitJobs)"};
  // Slurm says this of every association or QOS limit, the job count among them: it passes
  // only if the user's own jobs in the queue are what hits it.
  if (has("violates accounting/qos policy")) {
    return {user_has_queued_jobs,
            user_has_queued_jobs ? "an accounting or QOS limit while this user's jobs are queued"
                                 : "an accounting or QOS policy (with nothing of this user "
                                   "queued: the job itself breaks it)"};
  }
  if (has("temporarily unable to accept job") || has("resource temporarily unavailable")) {
    return {true, "the controller is full or busy (MaxJobCount)"};
  }
  if (has("unable to contact slurm controller") || has("socket timed out") ||
      has("zero bytes were transmitted") || has("connection refused") || has("connect failure")) {
    return {true, "the controller does not answer"};
  }
  return {false, "sbatch refused the job"};
}

std::optional<int> parse_job_limit(const std::string& text) {
  std::optional<int> least;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    for (const std::string& f : split(trim(line), '|')) {
      if (f.empty() || f.size() > 9 || f.find_first_not_of("0123456789") != std::string::npos) {
        continue;
      }
      const int v = std::stoi(f);
      if (v > 0 && (!least || v < *least)) least = v;
    }
  }
  return least;
}

std::map<std::string, QueuedTask> SlurmCluster::queued() const {
  const CommandOutput o = run_command({"squeue", "-h", "-r", "-u", user_id(), "-o", "%i|%T|%j"});
  if (!o.ok()) throw ExecutorError(o.failure("squeue"));
  return parse_squeue(o.out);
}

std::map<std::string, JobEnd> SlurmCluster::ends(const std::vector<std::string>& jobs) const {
  std::map<std::string, JobEnd> found;
  if (jobs.empty()) return found;
  auto missing = [&] {
    std::vector<std::string> m;
    for (const std::string& j : jobs) {
      if (!found.contains(j)) m.push_back(j);
    }
    return m;
  };
  // scontrol keeps a finished job for MinJobAge seconds; one call lists them all.
  const CommandOutput sc = run_command({"scontrol", "show", "job", "-o"});
  if (sc.ok()) found = parse_job_records(sc.out, "scontrol");
  if (!missing().empty()) {
    std::string list;
    for (const std::string& j : missing()) list += (list.empty() ? "" : ",") + j;
    // Where accounting is off, sacct fails ("accounting storage is disabled"): no record.
    const CommandOutput sa =
        run_command({"sacct", "-X", "-n", "-P", "-o", "JobID,State,ExitCode", "-j", list});
    if (sa.ok()) found.merge(parse_sacct(sa.out));
  }
  if (!missing().empty()) {
    const std::string cfg = config();
    const auto type = config_value(cfg, "JobCompType");
    const auto loc = config_value(cfg, "JobCompLoc");
    if (type && type->find("filetxt") != std::string::npos && loc) {
      std::ifstream f(*loc);  // readable where the driver shares the controller's disk
      std::stringstream text;
      text << f.rdbuf();
      for (auto& [job, e] : parse_job_records(text.str(), "jobcomp")) found.emplace(job, e);
    }
  }
  std::map<std::string, JobEnd> out;
  for (const std::string& j : jobs) {
    if (found.contains(j)) out[j] = found[j];
  }
  return out;
}

std::string SlurmCluster::submit(const std::vector<std::string>& args,
                                 const std::string& script) const {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script);
  constexpr double kSbatchSeconds = 30;
  const CommandOutput o = run_command(argv, kSbatchSeconds);
  if (o.timed_out) {
    throw SubmitRefused(
        fmt::format("sbatch {} did not answer in {:.0f} s ({})", script, kSbatchSeconds,
                    trim(o.err).empty() ? "no word from it" : trim(o.err)),
        classify_sbatch_refusal(o.err.empty() ? "Socket timed out" : o.err, true), true);
  }
  if (o.status > 0) {
    const bool mine = !queued().empty();
    throw SubmitRefused(o.failure("sbatch " + script), classify_sbatch_refusal(o.err, mine),
                        false);
  }
  if (!o.ok()) throw ExecutorError(o.failure("sbatch " + script));
  // --parsable prints "jobid" or "jobid;cluster".
  const std::string id = trim(o.out).substr(0, trim(o.out).find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw ExecutorError(
        fmt::format("sbatch {}: no job id in its answer '{}'", script, trim(o.out)));
  }
  return id;
}

std::string SlurmCluster::config() const {
  if (config_.empty()) {
    const CommandOutput o = run_command({"scontrol", "show", "config"});
    if (!o.ok()) throw ExecutorError(o.failure("scontrol show config"));
    config_ = o.out;
  }
  return config_;
}

int SlurmCluster::max_array_size() const {
  const auto v = config_value(config(), "MaxArraySize");
  try {
    return v ? std::max(1, std::stoi(*v)) : 1001;  // 1001: Slurm's default
  } catch (const std::exception&) {
    return 1001;
  }
}

int SlurmCluster::room_in_queue(const std::string& qos, std::string& why) const {
  int room = INT_MAX;
  auto tighter = [&](int left, std::string what) {
    if (left < room) {
      room = std::max(0, left);
      why = std::move(what);
    }
  };
  const std::string cfg = config();
  const auto max_jobs = config_value(cfg, "MaxJobCount");
  if (max_jobs && max_jobs->find_first_not_of("0123456789") == std::string::npos &&
      !max_jobs->empty() && max_jobs->size() < 10) {
    // Every job record of every user, one line per array task already split off.
    const CommandOutput o = run_command({"squeue", "-h", "-r", "-t", "all", "-o", "%i"});
    if (!o.ok()) throw ExecutorError(o.failure("squeue"));
    // Only job ids count. squeue may exit 0 having printed what it could not load among them
    // ("slurm_load_partitions: Unable to contact slurm controller", seen while a controller
    // stopped): such a listing is not the queue, and the room is not judged from it.
    static const std::regex kJobId(R"(^[0-9]+(_[0-9]+)?$)");
    int records = 0;
    std::istringstream lines(o.out);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty()) continue;
      if (!std::regex_match(line, kJobId))
        throw ExecutorError("squeue listed something other than job ids: " + line);
      ++records;
    }
    // The controller refused the job that would have made the count MaxJobCount - 1 less
    // one on Slurm 22.05 (3 records in, MaxJobCount 4): keep one below that.
    const int limit = std::stoi(*max_jobs);
    tighter(limit - 1 - records,
            fmt::format("the controller's MaxJobCount {} ({} job records now, finished ones "
                        "included for MinJobAge)",
                        limit, records));
  }
  const auto accounting = config_value(cfg, "AccountingStorageType");
  if (accounting && accounting->find("slurmdbd") != std::string::npos) {
    const passwd* pw = ::getpwuid(::getuid());
    const std::string user = pw ? pw->pw_name : user_id();
    const int mine = static_cast<int>(queued().size());
    const CommandOutput a = run_command(
        {"sacctmgr", "-n", "-P", "show", "assoc", "where", "user=" + user, "format=MaxSubmit"});
    if (a.ok()) {
      if (const auto limit = parse_job_limit(a.out)) {
        tighter(*limit - mine, fmt::format("MaxSubmitJobs {} of user {} ({} queued)", *limit,
                                           user, mine));
      }
    }
    if (!qos.empty()) {
      const CommandOutput q = run_command(
          {"sacctmgr", "-n", "-P", "show", "qos", "where", "name=" + qos, "format=MaxSubmitPU"});
      if (q.ok()) {
        if (const auto limit = parse_job_limit(q.out)) {
          tighter(*limit - mine, fmt::format("MaxSubmitJobsPerUser {} of QOS {} ({} queued)",
                                             *limit, qos, mine));
        }
      }
    }
  }
  return room;
}

}  // namespace wetsweep
