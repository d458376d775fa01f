// The wetgranular Python package and the example notebook, on a store built here (a ramp study
// at L = 12 that finds F_s): the package's answers against the command line and run.h5
// (tests/python_package_check.py), the notebook executed by Jupyter's nbconvert with its three
// figures drawn, and the package installed by cmake --install finding the installed wetsweep.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;
const std::string kPython = "PYTHONPATH=" TEST_SOURCE_DIR "/../python WETSWEEP=" WETSWEEP_EXE " ";

class PythonPackage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = wetsim::testing::fresh_test_dir("python_package", "store");
    json study = wetsim::testing::transition_ramp_study("ramp", 30, 2);
    study["base"]["output"] = {{"snapshot_every", 20}};
    std::ofstream(dir_ + "/ramp.json") << study.dump(2);
    launch_ = sh(kSweep + " --db " + db() + " --jobs 2 launch " + dir_ + "/ramp.json");
  }
  void SetUp() override { ASSERT_EQ(launch_.rc, 0) << launch_.output; }
  static std::string db() { return dir_ + "/store/w.sqlite"; }
  static std::string dir_;
  static Outcome launch_;
};
std::string PythonPackage::dir_;
Outcome PythonPackage::launch_;

TEST_F(PythonPackage, AnswersEqualTheCommandLineAndRunH5) {
  const Outcome o =
      sh(kPython + "/usr/bin/python3 " TEST_SOURCE_DIR "/python_package_check.py " + db() + " ramp");
  EXPECT_EQ(o.rc, 0) << o.output;
  for (const char* line : {"results: 2 points equal results --json",
                           "runs: 4 runs equal results --runs-table --json",
                           "collapse: 1 points and the fit of B equal collapse --json",
                           "a missing store, study and run: WetgranularError",
                           "is withheld by runs() and results()"}) {
    EXPECT_NE(o.output.find(line), std::string::npos) << line << "\n" << o.output;
  }
}

// An interpreter without pandas (a pyenv or conda python3 first on PATH): the import says
// which interpreter lacks what, and the fix, instead of a bare ModuleNotFoundError.
TEST(PythonPackageImport, AMissingPandasNamesTheInterpreterAndTheFix) {
  const Outcome o = sh(kPython + "/usr/bin/python3 -c \"import sys; sys.modules['pandas'] = None; "
                                 "import wetgranular\" 2>&1");
  EXPECT_NE(o.rc, 0);
  EXPECT_NE(o.output.find("wetgranular needs pandas, which /usr/bin/python3 (Python 3."),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("apt-get install python3-pandas"), std::string::npos) << o.output;
}

TEST_F(PythonPackage, TheExampleNotebookRunsAndDrawsItsThreeFigures) {
  const std::string out = dir_ + "/notebook";
  const Outcome o = sh(kPython + "WETGRANULAR_DB=" + db() + " WETGRANULAR_STUDY=ramp "
                       "WETGRANULAR_FIGURE=" + dir_ + "/packing.png jupyter-nbconvert --to notebook "
                       "--execute " TEST_SOURCE_DIR "/../docs/examples/collapse.ipynb --output-dir " +
                       out);
  ASSERT_EQ(o.rc, 0) << o.output;
  const json nb = json::parse(std::ifstream(out + "/collapse.ipynb"));
  int figures = 0, errors = 0;
  for (const json& cell : nb["cells"]) {
    for (const json& output : cell.value("outputs", json::array())) {
      figures += output.contains("data") && output["data"].contains("image/png");
      errors += output.value("output_type", "") == "error";
    }
  }
  EXPECT_EQ(figures, 3);
  EXPECT_EQ(errors, 0);
  EXPECT_GT(fs::file_size(dir_ + "/packing.png"), 10000u);
}

// cmake --install puts the package where that prefix's python3 looks, and it finds the
// wetsweep installed with it.
TEST(PythonPackageInstall, AnInstalledPackageFindsTheInstalledWetsweep) {
  const std::string prefix = wetsim::testing::fresh_test_dir("python_package", "install");
  Outcome o = sh("cmake --install " WETGRANULAR_BUILD_DIR " --prefix " + prefix);
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh("cd / && PYTHONPATH=$(ls -d " + prefix +
         "/lib/python3*/dist-packages) /usr/bin/python3 -c 'import wetgranular; "
         "print(wetgranular.find_wetsweep())'");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(o.output, prefix + "/bin/wetsweep\n");
}

}  // namespace
