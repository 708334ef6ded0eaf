// A full disk must end a write with an error and leave nothing under the file's name (issue 19
// #7). A file-size limit (RLIMIT_FSIZE, with SIGXFSZ ignored) makes every write past it fail with
// EFBIG, as a full disk fails with ENOSPC, without needing a small file system.

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/resource.h>

namespace msdm {
namespace {

namespace fs = std::filesystem;

// Writes past 'bytes' fail while this lives.
class FileSizeLimit {
public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit l = old_;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
};

fs::path fresh_dir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos)
      return true;
  return false;
}

Lattice small_specimen(const fs::path& dir) {
  const auto toml = dir / "case.toml";
  std::ofstream(toml) << "problem = \"g65\"\nmaterials = \"" MSDM_SOURCE_DIR
                         "/cases/materials.toml\"\n[lattice]\nstencil = \"moore\"\n"
                         "plane = \"strain\"\nspacing_m = 100e-6\n[specimen]\n"
                         "material = \"Al6061\"\nnx = 40\nny = 12\n[sand]\ngrains = 1\n"
                         "[wheel]\nload_N = 130.0\n";
  return AbrasionSim(read_g65_case(toml.string()).runs.front().c).lattice();
}

TEST(FullDisk, TextFileIsNotPutInPlace) {
  const fs::path dir = fresh_dir("msdm_full_disk_text");
  const fs::path target = dir / "summary.json";
  {
    FileSizeLimit limit(1024);
    EXPECT_THROW(reports::write_text_atomically(target, std::string(64 * 1024, 'x')),
                 std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(has_temporaries(dir));
  reports::write_text_atomically(target, "{}\n"); // and without the limit it writes
  EXPECT_TRUE(fs::exists(target));
}

TEST(FullDisk, VtkFilesAreNotPutInPlace) {
  const fs::path dir = fresh_dir("msdm_full_disk_vtu");
  const Lattice lat = small_specimen(dir);
  SiteStrain zero;
  zero.tr_eps.assign(lat.size(), 0.0);
  zero.det_F_minus_1.assign(lat.size(), 0.0);
  const CellStrain cells = cell_volumetric_strain(lat);
  {
    FileSizeLimit limit(4096);
    EXPECT_THROW(reports::write_lattice_vtu(dir / "final.vtu", lat, zero, cells),
                 std::runtime_error);
    EXPECT_THROW(reports::write_frame_vtu(dir / "frame.vtu", lat), std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(dir / "final.vtu"));
  EXPECT_FALSE(fs::exists(dir / "frame.vtu"));
  EXPECT_FALSE(has_temporaries(dir));
  reports::write_lattice_vtu(dir / "final.vtu", lat, zero, cells);
  EXPECT_GT(fs::file_size(dir / "final.vtu"), 4096u);
}

} // namespace
} // namespace msdm
