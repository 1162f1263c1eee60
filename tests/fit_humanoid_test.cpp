// The committed sample model data/humanoid/model.json is exactly what ssch-fit makes from the
// URDF and the committed config with the documented command (README, "The sample robot"): the
// test runs that command and compares the two files byte for byte (a model holds no fit times
// unless --timings asks for them). Release: ~15 s on 2 cores.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/source_dir.hpp"

#ifndef SSCH_FIT_EXE
#error "SSCH_FIT_EXE must name the ssch-fit executable"
#endif

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FitHumanoid, CommittedModelIsReproducedFromTheUrdfAndConfig) {
  const fs::path data = ssch::test::sourceDir() / "data/humanoid";
  const fs::path out =
      fs::temp_directory_path() / ("ssch_fit_humanoid_test_" + std::to_string(::getpid()));
  fs::create_directories(out);
  const std::string command =
      std::string("'") + SSCH_FIT_EXE + "' '" + (data / "humanoid.urdf").string() + "' --config '" +
      (data / "fit-config.json").string() + "' --acceleration 20 --deceleration 20 --quiet -o '" +
      (out / "model.json").string() + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  const std::string fitted = slurp(out / "model.json");
  fs::remove_all(out);
  const std::string committed = slurp(data / "model.json");
  ASSERT_FALSE(committed.empty());
  EXPECT_TRUE(fitted == committed)
      << "data/humanoid/model.json is not what ssch-fit makes from the URDF: regenerate it with "
         "the command in README, \"The sample robot\"";
}

}  // namespace
