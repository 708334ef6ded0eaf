// The output folder is claimed before any solve: bad paths are refused naming --out, and a
// second writer into a locked folder is refused until the first lets go.
#include "msdm/input_error.hpp"
#include "msdm_reports/output_folder.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

namespace fs = std::filesystem;
using msdm::InputError;
using msdm::reports::OutputFolder;

namespace {
std::string refusal(const fs::path& dir) {
  try {
    OutputFolder f(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST(OutputFolder, BadPathsAreRefusedNamingTheOption) {
  const fs::path base = fs::temp_directory_path() / "msdm_output_folder";
  fs::remove_all(base);
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  EXPECT_NE(refusal(base / "a_file").find("'--out'"), std::string::npos);
  EXPECT_NE(refusal(base / "a_file").find("not a folder"), std::string::npos);
  EXPECT_NE(refusal(base / "a_file" / "below").find("cannot be created"), std::string::npos);
  EXPECT_NE(refusal("").find("empty path"), std::string::npos);
  EXPECT_EQ(refusal(base / "new" / "nested"), "");
  EXPECT_TRUE(fs::is_directory(base / "new" / "nested"));
  EXPECT_FALSE(fs::exists(base / "new" / "nested" / ".msdm.lock")); // released and removed
}

TEST(OutputFolder, ASecondWriterIsRefusedWhileTheFirstHoldsIt) {
  const fs::path dir = fs::temp_directory_path() / "msdm_output_folder_lock";
  fs::remove_all(dir);
  {
    OutputFolder first(dir);
    const std::string m = refusal(dir);
    EXPECT_NE(m.find("another msdm tool is writing into it"), std::string::npos) << m;
    EXPECT_NE(m.find(std::to_string(::getpid())), std::string::npos) << m;
    OutputFolder rank1(dir, false); // a secondary MPI rank does not take the lock
  }
  EXPECT_EQ(refusal(dir), ""); // free again once the first is gone
}
