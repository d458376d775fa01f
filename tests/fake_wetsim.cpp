// A fake worker for the driver-level F_s tests (test_fs_coverage.cpp): `run REQUEST --out DIR`
// answers a fixed-force trial from the synthetic law of synthetic_thresholds.h (F_s, sigma and
// the study's salt from FAKE_FS, FAKE_SIGMA, FAKE_SALT) without simulating, writing spec.json
// and a checksummed result.json as wetsim would; every other verb (the spec oracle) is handed
// to the real wetsim (WETSIM_EXE), so the driver plans exactly as with it, but `inspect` of its
// own folders, which hold no run.h5. FAKE_STOP_AFTER stops the driver midway (below).
// FAKE_SPEED=S (particle-steps per second) makes the fake a machine of known speed: `bench`
// prints S for its capillary scene, and each trial reports the wall seconds the real worker
// would take at S for the particle-steps it would run (N x its planned steps, less the forcing
// an early-stopping arrest leaves out), so that a dry run's prediction can be held against the
// launch's worker time with no clock in the verdict.
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "contract/exit_codes.h"
#include "contract/result_checksum.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "synthetic_thresholds.h"

namespace {

double env_number(const char* name) {
  const char* v = std::getenv(name);
  if (!v) {
    std::cerr << "fake_wetsim: " << name << " is not set\n";
    std::exit(wetcontract::kExitBadInput);
  }
  return std::atof(v);
}

// N and the planned steps of a spec, from the real wetsim's `spec` ("hash H, N disks, dt D, at
// most S steps"): the cost as the driver's plan counts it.
struct Cost {
  double n_disks = 0, steps = 0, dt = 0;
};
Cost spec_cost(const std::string& request) {
  Cost c;
  const std::string cmd = std::string(WETSIM_EXE) + " spec " + request + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return c;
  char line[4096];
  while (std::fgets(line, sizeof line, p)) {
    char hash[64];
    if (std::sscanf(line, "hash %63[^,], %lf disks, dt %lf, at most %lf steps", hash, &c.n_disks,
                    &c.dt, &c.steps) == 4)
      break;
  }
  pclose(p);
  return c;
}

int run(const std::string& request, const std::string& dir) {
  using nlohmann::json;
  std::ifstream in(request);
  const json spec = json::parse(in, nullptr, false);
  if (spec.is_discarded()) {
    std::cerr << "fake_wetsim: " << request << ": not JSON\n";
    return wetcontract::kExitBadInput;
  }
  // FAKE_STOP_AFTER=K with FAKE_COUNTER=FILE: the K-th trial this fake answers first stops its
  // driver with SIGTERM, as an operator or a scheduler would, so a test interrupts a study
  // midway on an event (this trial) and not on a clock. The trial is lost with it (the driver
  // stops its workers) and runs again on resume.
  if (const char* stop = std::getenv("FAKE_STOP_AFTER")) {
    const std::string counter = std::getenv("FAKE_COUNTER") ? std::getenv("FAKE_COUNTER") : "";
    long count = 0;
    std::ifstream(counter) >> count;
    std::ofstream(counter) << ++count << "\n";
    if (count == std::atol(stop)) {
      kill(getppid(), SIGTERM);
      pause();  // until the stopping driver's SIGTERM ends this trial unanswered, as it would a run
    }
  }
  const json& stage = spec["forcing"]["schedule"].back();
  wetsweep::synthetic::Law law{env_number("FAKE_FS"), env_number("FAKE_SIGMA"), 0};
  const auto t =
      wetsweep::synthetic::run_trial(law, static_cast<std::uint64_t>(env_number("FAKE_SALT")),
                                     spec["preparation"]["seed"].get<std::int64_t>(),
                                     stage["F_e"].get<double>(), stage["duration"].get<double>());
  std::ofstream(dir + "/" + wetcontract::kSpecFile) << spec.dump(2) << "\n";
  wetcontract::ResultDocument d;
  d.spec_hash = std::filesystem::path(dir).filename().string();  // the folder is the run id
  d.outcome = t.arrested ? wetcontract::kOutcomeArrested : wetcontract::kOutcomeFluid;
  d.steps_taken = 1;
  d.performance.wall_seconds = 0.001;
  if (const char* speed = std::getenv("FAKE_SPEED")) {
    const Cost c = spec_cost(request);
    if (c.steps <= 0 || c.dt <= 0) {
      std::cerr << "fake_wetsim: the real wetsim's spec gave no cost for " << request << "\n";
      return wetcontract::kExitIo;
    }
    const double unrun = t.arrested ? (stage["duration"].get<double>() - t.arrest_time) / c.dt : 0;
    d.performance.particle_steps_per_second = std::atof(speed);
    d.performance.wall_seconds = c.n_disks * (c.steps - unrun) / std::atof(speed);
  }
  wetcontract::StepRecord step;
  step.kind = "fixed";
  step.F_e = t.F;
  step.arrest_time = t.arrested ? std::optional<double>(t.arrest_time) : std::nullopt;
  step.state = *d.outcome;
  d.steps.push_back(step);
  json r = wetcontract::write_document(d);
  r[wetcontract::kResultChecksumKey] = wetcontract::result_checksum(r);
  const std::string tmp = dir + "/" + wetcontract::kResultFile + ".tmp";
  std::ofstream(tmp) << r.dump(2) << "\n";
  return std::rename(tmp.c_str(), (dir + "/" + wetcontract::kResultFile).c_str()) == 0
             ? wetcontract::kExitOk
             : wetcontract::kExitIo;
}

// `inspect DIR [--partial]` of a folder this fake wrote: it holds no run.h5 and no checkpoint,
// so the real inspect would call it incomplete; its result.json is checked as the real one is.
int inspect(const std::string& dir) {
  const std::string file = dir + "/" + wetcontract::kResultFile;
  std::ifstream in(file);
  const nlohmann::json r = nlohmann::json::parse(in, nullptr, false);
  if (const std::string why = wetcontract::result_checksum_problem(r); !why.empty()) {
    std::cout << file << ": " << why << "\n";
    return wetcontract::kExitIo;
  }
  try {
    wetcontract::read_result(r, file);
  } catch (const wetcontract::DocumentError& e) {
    std::cout << e.what() << "\n";
    return wetcontract::kExitIo;
  }
  std::cout << file << ": OK (checksum verified)\n";
  return wetcontract::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "run" && args.size() >= 4 && args[2] == "--out") {
    return run(args[1], args[3]);
  }
  if (args.size() >= 2 && args[0] == "inspect") return inspect(args[1]);
  if (!args.empty() && args[0] == "bench" && std::getenv("FAKE_SPEED")) {
    std::cout << "scene L N threads particle-steps/s\ncapillary 18 280 1 " << std::getenv("FAKE_SPEED")
              << "\n";
    return wetcontract::kExitOk;
  }
  execv(WETSIM_EXE, argv);  // the spec oracle and everything else: the real wetsim
  std::cerr << "fake_wetsim: cannot execute " << WETSIM_EXE << "\n";
  return wetcontract::kExitIo;
}
