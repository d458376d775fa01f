// The house's rules, checked on its own sources: the run folder's file names are the contract's
// (contract/run_folder_files.h) and no C++ source of the engine, the store or the driver spells
// one itself (tests and scripts are left out: they read the files as a user does, by name);
// and every source file is named in docs/layout.md, the one map of the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(TEST_SOURCE_DIR).parent_path();

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The C++ code of a source file with its comments blanked (string literals kept), so that a
// comment may name a file in prose.
std::string code_of(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  enum { kCode, kString, kChar, kLine, kBlock } at = kCode;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i], next = i + 1 < text.size() ? text[i + 1] : '\0';
    switch (at) {
      case kCode:
        if (c == '/' && next == '/') at = kLine, out += ' ';
        else if (c == '/' && next == '*') at = kBlock, out += ' ';
        else {
          if (c == '"') at = kString;
          if (c == '\'') at = kChar;
          out += c;
        }
        break;
      case kString:
      case kChar:
        out += c;
        if (c == '\\' && i + 1 < text.size()) out += text[++i];
        else if ((at == kString && c == '"') || (at == kChar && c == '\'')) at = kCode;
        break;
      case kLine:
        if (c == '\n') at = kCode, out += c;
        break;
      case kBlock:
        if (c == '*' && next == '/') at = kCode, ++i;
        else if (c == '\n') out += c;
        break;
    }
  }
  return out;
}

std::vector<fs::path> sources(const std::vector<std::string>& rooms) {
  std::vector<fs::path> out;
  for (const std::string& room : rooms) {
    for (const auto& e : fs::recursive_directory_iterator(kRoot / room)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".cpp" || ext == ".h")) out.push_back(e.path());
    }
  }
  return out;
}

// The names the contract gives the run folder's files: every `= "..."` of its header.
std::set<std::string> contract_names() {
  std::set<std::string> names;
  const std::string header = code_of(read(kRoot / "contract/run_folder_files.h"));
  const std::regex defined(R"re(inline constexpr const char\* k\w+ = "([^"]+)";)re");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), defined);
       it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  return names;
}

TEST(HouseRules, RunFolderNamesAreSpeltOnlyInTheContract) {
  const std::set<std::string> names = contract_names();
  ASSERT_TRUE(names.count("result.json") && names.count("worker.log") && names.count("run.h5"))
      << "contract/run_folder_files.h no longer reads as expected";
  // A literal that is one of the names, or a path ending in one ("../p/run.h5"); prose in a
  // message ("result.json is missing") names a file to a reader and is not a path.
  std::string alternatives;
  for (const std::string& n : names)
    alternatives += (alternatives.empty() ? "" : "|") + std::regex_replace(n, std::regex(R"(\.)"), R"(\.)");
  const std::regex spelt("\"([^\"\\s]*/)?(" + alternatives + ")\"");
  std::vector<std::string> found;
  for (const fs::path& p : sources({"sim", "sweep", "store", "cli", "contract"})) {
    if (p.filename() == "run_folder_files.h") continue;
    const std::string code = code_of(read(p));
    std::istringstream lines(code);
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      std::smatch m;
      if (std::regex_search(line, m, spelt))
        found.push_back(fs::relative(p, kRoot).string() + ":" + std::to_string(number) + ": " +
                        m.str(0));
    }
  }
  std::string list;
  for (const std::string& f : found) list += "\n  " + f;
  EXPECT_TRUE(found.empty()) << "run-folder names spelt outside contract/run_folder_files.h:"
                             << list;
}

// docs/layout.md names every source file of the engine, the store, the driver, the contract and
// the command lines: by its stem (`pair_forces.*`), its name (`box.h`) or its path.
TEST(HouseRules, EverySourceFileIsNamedInTheLayout) {
  const std::string layout = read(kRoot / "docs/layout.md");
  ASSERT_GT(layout.size(), 1000u);
  std::vector<std::string> unnamed;
  for (const fs::path& p : sources({"sim", "sweep", "store", "contract", "cli"})) {
    const std::string rel = fs::relative(p, kRoot).string();
    const std::string stem = p.stem().string(), name = p.filename().string();
    const std::string rel_stem = fs::relative(p.parent_path() / stem, kRoot).string();
    bool named = false;
    for (const std::string& form : {stem + ".*", name, rel, rel_stem + ".*"})
      named = named || layout.find("`" + form + "`") != std::string::npos;
    if (!named) unnamed.push_back(rel);
  }
  std::sort(unnamed.begin(), unnamed.end());
  std::string list;
  for (const std::string& f : unnamed) list += "\n  " + f;
  EXPECT_TRUE(unnamed.empty()) << "source files docs/layout.md does not name:" << list;
}

// No member description is written twice in the run-folder documents (contract/*.h): one that
// two documents share is a constant of contract/shared_fields.h.
TEST(HouseRules, NoDocumentMemberIsDescribedTwice) {
  std::map<std::string, std::string> first_seen;
  std::vector<std::string> twice;
  const std::regex described(R"re(v\("(\w+)",\s*s\.\w+,\s*"((?:[^"\\]|\\.)*)")re");
  for (const fs::path& p : sources({"contract"})) {
    const std::string code = read(p);
    for (auto it = std::sregex_iterator(code.begin(), code.end(), described);
         it != std::sregex_iterator(); ++it) {
      const std::string text = (*it)[2], where = p.filename().string() + ": " + (*it)[1].str();
      const auto [at, fresh] = first_seen.emplace(text, where);
      if (!fresh) twice.push_back("\"" + text + "\": " + at->second + " and " + where);
    }
  }
  EXPECT_GT(first_seen.size(), 30u);  // the checker reads the documents
  std::string list;
  for (const std::string& t : twice) list += "\n  " + t;
  EXPECT_TRUE(twice.empty()) << "descriptions written twice:" << list;
}

// The checker itself: it finds a spelt name in code and passes it in a comment.
TEST(HouseRules, TheCheckerSeesCodeAndNotComments) {
  const std::string code = code_of("x = \"a/result.json\"; // \"worker.log\"\n/* \"run.h5\" */ y;");
  EXPECT_NE(code.find("\"a/result.json\""), std::string::npos);
  EXPECT_EQ(code.find("worker.log"), std::string::npos);
  EXPECT_EQ(code.find("run.h5"), std::string::npos);
  EXPECT_NE(code_of("s = \"a \\\" // b\";").find("// b"), std::string::npos);
}

}  // namespace
