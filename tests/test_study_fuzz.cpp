// Garbage in, for study definitions: 10,000 mutated studies (tests/fuzz_json.h, seeded with
// every study in studies/; case k is replayable by its index) read and expanded as `wetsweep
// launch` does before it asks wetsim about the specs. Each is accepted or refused with a
// StudyError naming the study file; any other exception, a crash, a hang or an expansion that
// runs away (a huge range, a product of axes) fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fuzz_json.h"
#include "study/study.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;

TEST(StudyFuzz, TenThousandBrokenStudiesAreRefusedByNameNeverACrash) {
  std::vector<nlohmann::json> seeds;
  for (const auto& e : fs::directory_iterator(TEST_SOURCE_DIR "/../studies")) {
    if (e.path().extension() == ".json")
      seeds.push_back(nlohmann::json::parse(std::ifstream(e.path())));
  }
  ASSERT_GE(seeds.size(), 10u);
  wetsim::testing::JsonFuzzer fuzz(seeds, 20261216);
  const std::string file = wetsim::testing::fresh_test_dir("study_fuzz", "cases") + "/study.json";
  int accepted = 0, refused = 0;
  std::size_t most_runs = 0;
  const auto [first, last] = wetsim::testing::fuzz_cases(10000);
  for (std::uint64_t k = first; k < last; ++k) {
    const std::string text = fuzz.text(k);
    if (last - first == 1) std::cout << "case " << k << ":\n" << text.substr(0, 2000) << "\n";
    std::ofstream(file, std::ios::trunc | std::ios::binary) << text;
    try {
      const Study s = read_study(file);
      most_runs = std::max(most_runs, expand(s).size());
      ++accepted;
    } catch (const StudyError& e) {
      const std::string why = e.what();
      if (last - first == 1) std::cout << "refused: " << why << "\n";
      ++refused;
      ASSERT_NE(why.find("study " + file), std::string::npos) << "case " << k << ": " << why;
      ASSERT_LT(why.size(), 2000u) << "case " << k << ": the message repeats the input";
    } catch (const std::exception& e) {
      FAIL() << "case " << k << " threw " << typeid(e).name() << ": " << e.what() << "\n"
             << text.substr(0, 400);
    }
  }
  std::cout << "study fuzz: 10000 cases: " << accepted << " accepted (at most " << most_runs
            << " runs), " << refused << " refused\n";
  if (last - first < 10000) return;  // a replay
  EXPECT_GT(refused, 3000);
}

}  // namespace
}  // namespace wetsweep
