#include "commands/command_table.h"

#include <cerrno>
#include <cstring>
#include <iostream>

#include "contract/exit_codes.h"
#include "io/checkpoint.h"
#include "io/file_util.h"
#include "io/h5_error.h"
#include "spec/spec_error.h"

namespace wetsim {

int printed(const char* command, const char* what) {
  std::cout.flush();
  if (std::cout) return wetcontract::kExitOk;
  std::cerr << "wetsim " << command << ": cannot write " << what << ": " << std::strerror(errno)
            << "\n";
  return wetcontract::kExitIo;
}

std::vector<Command> command_table(CLI::App& app) {
  std::vector<Command> all;
  for (auto file : {run_commands, document_commands, bench_commands}) {
    for (Command& c : file(app)) all.push_back(std::move(c));
  }
  return all;
}

int run_chosen(const std::vector<Command>& table) {
  using namespace wetcontract;
  try {
    for (const Command& c : table) {
      if (*c.sub) return c.run();
    }
  } catch (const SpecError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const CheckpointError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const IoError& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const H5Error& e) {
    std::cerr << "wetsim: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "wetsim: error: " << e.what() << "\n";
    return 1;
  }
  return kExitOk;
}

}  // namespace wetsim
