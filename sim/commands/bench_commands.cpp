// `wetsim bench` (particle-steps per second on the test scenes) and its subcommands: the
// accuracy ladder, checkpoint write time, and the pair law's arithmetic floor (sim/tools).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>
#include <string>
#include <vector>

#include "commands/command.h"
#include "spec/variants.h"
#include "tools/accuracy_ladder.h"
#include "tools/arithmetic_floor.h"
#include "tools/bench.h"
#include "tools/checkpoint_bench.h"

namespace wetsim {

namespace {

Command bench_command(CLI::App& app, CLI::App*& bench_cmd) {
  bench_cmd = app.add_subcommand("bench", "particle-steps per second on the test scenes");
  auto bopt = std::make_shared<BenchOptions>();
  bench_cmd->add_option("--L", bopt->sizes, "box sizes")->delimiter(',');
  bench_cmd
      ->add_option("--integrator", bopt->integrator,
                   fmt::format("{}", fmt::join(kIntegratorNames, " or ")))
      ->check(CLI::IsMember(std::vector<std::string>(kIntegratorNames.begin(),
                                                     kIntegratorNames.end())));
  bench_cmd->add_option("--particle-steps", bopt->particle_steps, "timed work per scene");
  bench_cmd->add_option("--skin", bopt->skin, "numerics.skin of every scene")
      ->check(CLI::Range(0.01, 2.0));
  bench_cmd
      ->add_option("--threads", bopt->threads,
                   "numerics.threads of every scene (a list: one row each)")
      ->check(CLI::Range(1, 256));
  bench_cmd->add_option("--warmup", bopt->warmup_tau, "tau of forcing before timing");
  bench_cmd
      ->add_option("--bridge-events", bopt->bridge_events,
                   "numerics.bridge_events of the capillary scenes (a list: one row each)")
      ->delimiter(',')
      ->check(CLI::IsMember({"exact", "step"}));
  bench_cmd
      ->add_option("--pair-kernel", bopt->pair_kernels,
                   "numerics.pair_kernel of every scene (a list: one row each); full-avx512, "
                   "full-avx2 and full-scalar hold the full kernel to those lanes")
      ->delimiter(',')
      ->check(CLI::IsMember({"half", "full", "full-avx512", "full-avx2", "full-scalar"}));
  bench_cmd->add_flag("--repulsion-all-sizes", bopt->repulsion_only_all_sizes,
                      "repulsion-only scene at every size, not only L = 40");
  return {bench_cmd, [bopt] { return bench(*bopt); }};
}

struct AccuracyArguments {
  LadderOptions ladder;
  bool quick = false;
};

Command accuracy_command(CLI::App& bench_cmd) {
  auto* acc = bench_cmd.add_subcommand(
      "accuracy", "error against cost over a ladder of time steps (both integrators, exponents)");
  auto a = std::make_shared<AccuracyArguments>();
  LadderOptions& lopt = a->ladder;
  acc->add_option("--dt", lopt.dts, "the ladder of time steps")->delimiter(',');
  acc->add_option("--average", lopt.average_tau, "tau of the <Delta v_y> average");
  acc->add_option("--integrators", lopt.integrators, "labels: verlet, verlet-step, gear5")
      ->delimiter(',')
      ->check(CLI::IsMember({"verlet", "verlet-step", "gear5"}));
  acc->add_option("--exponents", lopt.exponents, "repulsion exponents")
      ->delimiter(',')
      ->check(CLI::IsMember({0.5, 1.5}));
  acc->add_option("--csv", lopt.csv, "write the rows to this CSV file");
  acc->add_flag("--quick", a->quick, "short averages (100 tau) and three rungs: a smoke run");
  return {acc, [a] {
            if (a->quick) {
              a->ladder.average_tau = 100;
              a->ladder.energy_tau = 5;
              a->ladder.warmup_tau = 50;
              a->ladder.dts = {2e-3, 1e-3, 5e-4};
            }
            return accuracy_ladder(a->ladder);
          }};
}

Command checkpoint_command(CLI::App& bench_cmd) {
  auto* ckpt = bench_cmd.add_subcommand(
      "checkpoint", "seconds per checkpoint write against run.h5's size: in place and by copy");
  auto copt = std::make_shared<CheckpointBenchOptions>();
  ckpt->add_option("--sizes", copt->sizes_mb, "run.h5 sizes in MB")->delimiter(',');
  ckpt->add_option("--disks", copt->disks, "disks per snapshot")->check(CLI::Range(2, 100000));
  ckpt->add_option("--frames", copt->frames_per_checkpoint, "snapshots per checkpoint")
      ->check(CLI::Range(1, 100000));
  ckpt->add_option("--repeats", copt->repeats, "timings of each way per size")
      ->check(CLI::Range(1, 1000));
  ckpt->add_option("--dir", copt->dir, "folder for the scratch file");
  return {ckpt, [copt] { return checkpoint_bench(*copt); }};
}

Command floor_command(CLI::App& bench_cmd) {
  auto* floor_cmd = bench_cmd.add_subcommand(
      "floor", "the a = 1/2 pair law's arithmetic alone on this CPU: the floor under the kernels");
  auto fopt = std::make_shared<ArithmeticFloorOptions>();
  floor_cmd->add_option("--seconds", fopt->seconds, "timed seconds per measurement and turn")
      ->check(CLI::Range(0.01, 60.0));
  floor_cmd->add_option("--repeats", fopt->repeats, "turns; the best is printed")
      ->check(CLI::Range(1, 100));
  return {floor_cmd, [fopt] { return arithmetic_floor(*fopt); }};
}

}  // namespace

// The subcommands first in the table: `bench accuracy` also sets `bench`.
std::vector<Command> bench_commands(CLI::App& app) {
  CLI::App* bench_cmd = nullptr;
  Command bench = bench_command(app, bench_cmd);
  std::vector<Command> out = {accuracy_command(*bench_cmd), checkpoint_command(*bench_cmd),
                              floor_command(*bench_cmd)};
  out.push_back(std::move(bench));
  return out;
}

}  // namespace wetsim
