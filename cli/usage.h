// The command-line conventions both tools keep: `--version` says what was built (version, git
// commit, build type, and what the tool adds, e.g. the CPU's kernels); a usage error exits 2
// (kExitBadInput, as the exit-code table says) with the offending word and the nearest valid
// one ("staus: no such command; did you mean status?"), never CLI11's own codes (104-109).
#pragma once

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "contract/build_record.h"
#include "contract/exit_codes.h"
#include "contract/nearest_word.h"
#include "version.h"

namespace wetcli {

// "wetsim 1.0.0 (commit 3f2a..., Release build)", the compiler and its flags, and `extra` on
// the lines after.
inline std::string version_text(const std::string& tool, const std::string& extra = "") {
  std::string s = tool + " " WETGRANULAR_VERSION " (commit " WETGRANULAR_COMMIT
                  ", " WETGRANULAR_BUILD_TYPE " build)\ncompiler " WETGRANULAR_COMPILER
                  ", flags " WETGRANULAR_CXX_FLAGS;
  if (!extra.empty()) s += "\n" + extra;
  return s;
}

// The build as a result records it (contract/build_record.h); the run adds its pair kernel
// and host.
inline wetcontract::BuildRecord this_build() {
  wetcontract::BuildRecord b;
  b.version = WETGRANULAR_VERSION;
  b.commit = WETGRANULAR_COMMIT;
  b.build_type = WETGRANULAR_BUILD_TYPE;
  b.compiler = WETGRANULAR_COMPILER;
  b.flags = WETGRANULAR_CXX_FLAGS;
  return b;
}

namespace detail {

inline void collect(const CLI::App& app, std::vector<std::string>& commands,
                    std::vector<std::string>& options) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    collect(*sub, commands, options);
  }
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& name : o->get_lnames()) options.push_back("--" + name);
  }
}

// The word of argv that CLI11 could not place, with the nearest valid word, or "".
inline std::string offending_word(const CLI::App& app, int argc, char** argv) {
  std::vector<std::string> commands, options;
  collect(app, commands, options);
  bool command_seen = false;
  for (int k = 1; k < argc; ++k) {
    std::string w = argv[k];
    if (w.rfind("--", 0) == 0) {
      const std::string name = w.substr(0, w.find('='));
      if (std::find(options.begin(), options.end(), name) == options.end())
        return name + ": no such option" + wetcontract::did_you_mean(name, options);
    } else if (!command_seen && !w.empty() && w[0] != '-') {
      const bool after_option = k > 1 && std::string(argv[k - 1]).rfind("--", 0) == 0 &&
                                std::string(argv[k - 1]).find('=') == std::string::npos;
      if (std::find(commands.begin(), commands.end(), w) != commands.end()) {
        command_seen = true;
      } else if (!after_option) {
        const std::string guess = wetcontract::did_you_mean(w, commands);
        if (!guess.empty()) return w + ": no such command" + guess;
        std::string top;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
          top += (top.empty() ? "" : ", ") + sub->get_name();
        return w + ": no such command (commands: " + top + ")";
      }
    }
  }
  return "";
}

}  // namespace detail

// Parses argv. Returns -1 to go on, else the exit status: 0 after --help or --version, 2 after
// a usage error (told on stderr with the word and its nearest valid one).
inline int parse(CLI::App& app, int argc, char** argv, const std::string& tool) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string word = detail::offending_word(app, argc, argv);
    std::cerr << tool << ": " << (word.empty() ? e.what() : word) << "\n"
              << "Run " << tool << " --help for the commands and options.\n";
    return wetcontract::kExitBadInput;
  }
}

}  // namespace wetcli
