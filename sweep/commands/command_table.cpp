#include "commands/command_table.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "archive/archive_error.h"
#include "common/store_access.h"
#include "contract/exit_codes.h"
#include "driver/driver_lock.h"
#include "run_store.h"
#include "study/study.h"

namespace wetsweep {

int printed(int rc) {
  std::cout.flush();
  if (std::cout) return rc;
  std::cerr << "wetsweep: cannot write the output: " << std::strerror(errno) << "\n";
  return 4;
}

std::vector<Command> command_table(CLI::App& app, GlobalOptions& g) {
  std::vector<Command> all;
  for (auto room : {driver_commands, report_commands, archive_commands, tail_commands}) {
    for (Command& c : room(app, g)) all.push_back(std::move(c));
  }
  return all;
}

int run_chosen(const std::vector<Command>& table, const GlobalOptions& g) {
  try {
    for (const Command& c : table) {
      if (!*c.sub) continue;
      // A report reads the run folders where the store keeps them; --runs elsewhere is refused.
      if (c.reads_runs) check_runs_folder(g.driver.db, g.driver.runs_folder);
      return c.run();
    }
  } catch (const ArchiveError& e) {  // an archive damaged, or a file of it not written
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const StudyError& e) {  // bad input: a study, store or run that is not there
    std::cerr << "wetsweep: " << e.what() << "\n";
    return wetcontract::kExitBadInput;
  } catch (const LockError& e) {  // forget while a driver holds the store
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const wetstore::StoreError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const std::filesystem::filesystem_error& e) {  // e.g. a figure folder not writable
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {  // anything else (a damaged stored text): never a crash
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  }
  return 0;
}

}  // namespace wetsweep
