// SPDX-License-Identifier: Apache-2.0
// The file layer of src/io on what sits at a path: symbolic links, FIFOs and device nodes at an
// output path, 250-byte file names, a full device, stale temporaries of killed writers, unbounded
// inputs (/dev/zero, a huge sparse file), and output sets (a render's folder) written as one unit.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "atomic_write.h"
#include "output_set.h"
#include "png_write.h"
#include "media/lut/lut_file.h"
#include "media/io/medium_json.h"
#include "media/io/phase_curve_csv.h"
#include "media/presets.h"
#include "test_util.h"

namespace media {
namespace {

namespace fs = std::filesystem;

using test::read_bytes;
using test::write_bytes;

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

// A pid that belonged to a process that has exited (a reaped child; reuse within the test's
// lifetime would need the whole pid space to wrap).
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

class IoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("polyvol_io_files_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(IoFiles, WritingThroughASymbolicLinkReplacesItsTargetAndKeepsTheLink) {
  fs::create_directories(dir_ / "real");
  write_bytes(dir_ / "real" / "m.json", "old");
  fs::create_symlink("real/m.json", dir_ / "link.json");
  ASSERT_TRUE(io::write_file_atomic((dir_ / "link.json").string(), "new").ok());
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(read_bytes(dir_ / "real" / "m.json"), "new");
  // The temporary went next to the target (the only folder the rename can be atomic in).
  EXPECT_EQ(names_in(dir_ / "real"), std::set<std::string>{"m.json"});
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"link.json", "real"}));
}

TEST_F(IoFiles, ADanglingLinkCreatesItsTarget) {
  fs::create_symlink("target.txt", dir_ / "link.txt");
  ASSERT_TRUE(io::write_file_atomic((dir_ / "link.txt").string(), "x").ok());
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.txt"));
  EXPECT_EQ(read_bytes(dir_ / "target.txt"), "x");
}

TEST_F(IoFiles, AFifoIsWrittenThroughNotReplaced) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const auto w = io::write_file_atomic(fifo.string(), "through the pipe");
  char buf[64] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf);
  ::close(reader);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_EQ(std::string(buf, n > 0 ? std::size_t(n) : 0), "through the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(names_in(dir_), std::set<std::string>{"pipe"});
}

TEST_F(IoFiles, AFullDeviceGivesTheSystemsReasonAndStaysADevice) {
  // A private copy of /dev/full (character device 1:7): needs CAP_MKNOD (root).
  // Without CAP_MKNOD the system's /dev/full (a regression could not replace it without root).
  fs::path full = dir_ / "full";
  const bool private_node = ::mknod(full.c_str(), S_IFCHR | 0600, ::makedev(1, 7)) == 0;
  if (!private_node) full = "/dev/full";
  const auto w = io::write_file_atomic(full.string(), "data");
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find(std::strerror(ENOSPC)), std::string::npos) << w.error().message;
  EXPECT_NE(w.error().message.find(full.string()), std::string::npos) << w.error().message;
  EXPECT_TRUE(fs::is_character_file(full));
  EXPECT_EQ(names_in(dir_), private_node ? std::set<std::string>{"full"} : std::set<std::string>{});
}

TEST_F(IoFiles, ANullDeviceAcceptsEverything) {
  fs::path null = dir_ / "null";
  if (::mknod(null.c_str(), S_IFCHR | 0600, ::makedev(1, 3)) != 0) null = "/dev/null";  // not root
  ASSERT_TRUE(io::write_file_atomic(null.string(), "discarded").ok());
  EXPECT_TRUE(fs::is_character_file(null));
}

// /dev/stdout is a link into /proc: on a pipe it is a FIFO, redirected to a file it names that
// open file.  Both are written through (the file appended to, not replaced by a rename).
TEST_F(IoFiles, DevStdoutIsWrittenThroughOnAPipeAndOnAFile) {
  auto in_child = [](int out_fd) {
    const pid_t child = ::fork();
    if (child == 0) {
      ::dup2(out_fd, 1);
      ::_exit(io::write_file_atomic("/dev/stdout", "through stdout").ok() ? 0 : 1);
    }
    int status = -1;
    ::waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const int piped = in_child(fds[1]);
  ::close(fds[1]);
  char buf[64] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof buf);
  ::close(fds[0]);
  EXPECT_EQ(piped, 0);
  EXPECT_EQ(std::string(buf, n > 0 ? std::size_t(n) : 0), "through stdout");
  const fs::path file = dir_ / "stdout.txt";
  write_bytes(file, "before; ");
  const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(fd, 0);
  EXPECT_EQ(in_child(fd), 0);
  ::close(fd);
  EXPECT_EQ(read_bytes(file), "before; through stdout");
  EXPECT_EQ(names_in(dir_), std::set<std::string>{"stdout.txt"});
}

TEST_F(IoFiles, ADirectoryIsRefusedByName) {
  fs::create_directories(dir_ / "d");
  const auto w = io::write_file_atomic((dir_ / "d").string(), "x");
  ASSERT_FALSE(w.ok());
  EXPECT_NE(w.error().message.find(std::strerror(EISDIR)), std::string::npos) << w.error().message;
  EXPECT_TRUE(fs::is_directory(dir_ / "d"));
  EXPECT_TRUE(fs::is_empty(dir_ / "d"));
}

TEST_F(IoFiles, AFileNameOf250BytesIsWritable) {
  // NAME_MAX is 255: "<name>.tmp-<pid>-<n>" must be shortened for such a name.
  for (std::size_t len : {250u, 255u}) {
    const fs::path p = dir_ / std::string(len, 'a');
    const auto w = io::write_file_atomic(p.string(), "long");
    ASSERT_TRUE(w.ok()) << len << ": " << w.error().message;
    EXPECT_EQ(read_bytes(p), "long");
    EXPECT_EQ(names_in(dir_).size(), 1u);
    fs::remove(p);
  }
}

TEST_F(IoFiles, LibpngPrintsNothingAndItsReasonIsTheMessage) {
  // Wider than libpng's default user limit (1,000,000 columns): libpng refuses the header.  Its
  // default handlers printed "libpng warning: ..." and "libpng error: ..." on stderr, beside the
  // tool's own message.
  const int width = 1100000;
  const std::vector<std::uint8_t> rgb(std::size_t(width) * 3, 0);
  ::testing::internal::CaptureStderr();
  const auto w = io::write_png_rgb8((dir_ / "wide.png").string(), width, 1, rgb);
  const std::string printed = ::testing::internal::GetCapturedStderr();
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(printed, "");
  EXPECT_NE(w.error().message.find("libpng: "), std::string::npos) << w.error().message;
  EXPECT_NE(w.error().message.find("width"), std::string::npos) << w.error().message;
  EXPECT_EQ(names_in(dir_), std::set<std::string>{});
  // And a normal image goes through write_file_atomic: a full device gives the system's reason.
  const fs::path full = dir_ / "full";
  if (::mknod(full.c_str(), S_IFCHR | 0600, ::makedev(1, 7)) != 0) return;
  const auto f = io::write_png_rgb8(full.string(), 2, 2, std::vector<std::uint8_t>(12, 128));
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.error().message.find(std::strerror(ENOSPC)), std::string::npos) << f.error().message;
}

TEST_F(IoFiles, StaleTemporariesOfDeadWritersAreRemovedAndNothingElse) {
  const fs::path target = dir_ / "m.json";
  const std::string dead = std::to_string(dead_pid());
  const std::string mine = std::to_string(::getpid());
  write_bytes(dir_ / ("m.json.tmp-" + dead + "-0"), "stale");                  // a killed writer's: removed
  write_bytes(dir_ / ("m.json.tmp-" + mine + "-9999"), "live");                // this process's: kept
  write_bytes(dir_ / "m.json.tmp-1-0", "init's");                              // a live process's: kept
  write_bytes(dir_ / ("other.json.tmp-" + dead + "-0"), "another file's");     // another name's: kept
  write_bytes(dir_ / ("m.json.tmp-" + dead + "-0x"), "not our pattern");       // kept
  write_bytes(dir_ / ("m.json.tmp-" + dead), "not our pattern");               // kept
  ASSERT_TRUE(io::write_file_atomic(target.string(), "{}").ok());
  EXPECT_EQ(names_in(dir_), (std::set<std::string>{"m.json", "m.json.tmp-" + mine + "-9999", "m.json.tmp-1-0",
                                                   "other.json.tmp-" + dead + "-0", "m.json.tmp-" + dead + "-0x",
                                                   "m.json.tmp-" + dead}));
}

TEST_F(IoFiles, StaleTemporariesOfLongNamesAreFoundToo) {
  const fs::path target = dir_ / std::string(250, 'b');
  ASSERT_TRUE(io::write_file_atomic(target.string(), "1").ok());
  // The temporary a killed writer of this path would have left: the same name rule, a dead pid.
  const fs::path stale = io::temporary_path_for(target.string(), dead_pid(), 0);
  EXPECT_LE(stale.filename().string().size(), 255u);
  write_bytes(stale, "stale");
  ASSERT_TRUE(fs::exists(stale));
  ASSERT_TRUE(io::write_file_atomic(target.string(), "2").ok());
  EXPECT_EQ(names_in(dir_), std::set<std::string>{target.filename().string()});
}

TEST_F(IoFiles, ReadersRefuseUnboundedInputs) {
  // /dev/zero never ends: each reader stops at its documented cap and names the limit (the LUT
  // reader's cap, 512 MiB, takes seconds to reach this way: its stream case is the same code as
  // these, its size check is tested below).
  const auto m = load_medium("/dev/zero");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("limit"), std::string::npos) << m.error().message;
  const auto c = load_phase_curve_csv("/dev/zero");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("limit"), std::string::npos) << c.error().message;
}

TEST_F(IoFiles, RegularFilesOverTheCapAreRefusedBeforeReading) {
  // A sparse file one byte over the medium cap: refused from its size, without reading it.
  const fs::path big = dir_ / "big.json";
  write_bytes(big, "");
  fs::resize_file(big, medium_file_max_bytes + 1);
  const auto m = load_medium(big.string());
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.error().message.find("limit"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find(std::to_string(medium_file_max_bytes)), std::string::npos) << m.error().message;
  const fs::path lut = dir_ / "big.exr";
  write_bytes(lut, "");
  fs::resize_file(lut, lut_file_max_bytes + 1);
  const auto l = load_lut(lut.string());
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find(std::to_string(lut_file_max_bytes)), std::string::npos) << l.error().message;
  const fs::path csv = dir_ / "big.csv";
  write_bytes(csv, "");
  fs::resize_file(csv, phase_curve_csv_max_bytes + 1);
  const auto c = load_phase_curve_csv(csv.string());
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find(std::to_string(phase_curve_csv_max_bytes)), std::string::npos)
      << c.error().message;
}

TEST_F(IoFiles, SameFileComparesResolvedFilesNotSpellings) {
  write_bytes(dir_ / "a.json", "{}");
  fs::create_symlink("a.json", dir_ / "link.json");
  fs::create_hard_link(dir_ / "a.json", dir_ / "hard.json");
  fs::create_directories(dir_ / "sub");
  const std::string a = (dir_ / "a.json").string();
  EXPECT_TRUE(io::same_file(a, (dir_ / "sub" / ".." / "a.json").string()));
  EXPECT_TRUE(io::same_file(a, (dir_ / "link.json").string()));
  EXPECT_TRUE(io::same_file(a, (dir_ / "hard.json").string()));
  EXPECT_FALSE(io::same_file(a, (dir_ / "b.json").string()));
  // Two outputs not yet created: the same path however spelt.
  EXPECT_TRUE(io::same_file((dir_ / "new.csv").string(), (dir_ / "sub" / ".." / "new.csv").string()));
  EXPECT_FALSE(io::same_file((dir_ / "new.csv").string(), (dir_ / "new2.csv").string()));
  // Devices are written through, never replaced: /dev/null twice is fine.
  EXPECT_FALSE(io::same_file("/dev/null", "/dev/null"));
}

TEST_F(IoFiles, AnOutputSetAppearsWholeInANewFolder) {
  const fs::path out = dir_ / "render";
  {
    auto created = io::OutputSet::create(out.string(), "report.json");
    ASSERT_TRUE(created.ok()) << created.error().message;
    io::OutputSet set = std::move(created).value();
    ASSERT_TRUE(io::write_file_atomic(set.path("a.png"), "A").ok());
    EXPECT_FALSE(fs::exists(out)) << "nothing appears before the commit";
    ASSERT_TRUE(io::write_file_atomic(set.path("report.json"), R"({"files": ["a.png", "report.json"]})").ok());
    const auto c = set.commit();
    ASSERT_TRUE(c.ok()) << c.error().message;
  }
  EXPECT_EQ(names_in(out), (std::set<std::string>{"a.png", "report.json"}));
  EXPECT_EQ(names_in(dir_), std::set<std::string>{"render"});
}

TEST_F(IoFiles, AFailedOutputSetLeavesNothing) {
  const fs::path out = dir_ / "render";
  {
    auto set = io::OutputSet::create(out.string(), "report.json");
    ASSERT_TRUE(set.ok()) << set.error().message;
    ASSERT_TRUE(io::write_file_atomic(set.value().path("a.png"), "A").ok());
  }  // dropped without commit: the render failed
  EXPECT_EQ(names_in(dir_), std::set<std::string>{});
}

TEST_F(IoFiles, AnOutputSetReplacesThePreviousSetAndKeepsOtherFiles) {
  const fs::path out = dir_ / "render";
  fs::create_directories(out);
  write_bytes(out / "a.png", "old A");
  write_bytes(out / "reference.png", "old reference");
  write_bytes(out / "report.json", R"({"files": ["a.png", "reference.png", "report.json"]})");
  write_bytes(out / "notes.txt", "the user's");
  const std::string dead = std::to_string(dead_pid());
  fs::create_directories(out / ("report.json.tmp-" + dead + "-0"));  // a killed render's staging folder
  write_bytes(out / ("report.json.tmp-" + dead + "-0") / "a.png", "half");
  fs::create_directories(dir_ / ("render.tmp-" + dead + "-3"));  // and one of a render into a new folder
  {
    auto created = io::OutputSet::create(out.string(), "report.json");
    ASSERT_TRUE(created.ok()) << created.error().message;
    io::OutputSet set = std::move(created).value();
    ASSERT_TRUE(io::write_file_atomic(set.path("a.png"), "new A").ok());
    ASSERT_TRUE(io::write_file_atomic(set.path("report.json"), R"({"files": ["a.png", "report.json"]})").ok());
    EXPECT_EQ(read_bytes(out / "a.png"), "old A") << "the previous set stays whole until the commit";
    const auto c = set.commit();
    ASSERT_TRUE(c.ok()) << c.error().message;
  }
  EXPECT_EQ(names_in(out), (std::set<std::string>{"a.png", "notes.txt", "report.json"}));
  EXPECT_EQ(read_bytes(out / "a.png"), "new A");
  EXPECT_EQ(names_in(dir_), std::set<std::string>{"render"});
}

TEST_F(IoFiles, AnOutputSetRefusesAFileAtItsPath) {
  write_bytes(dir_ / "render", "a file");
  const auto set = io::OutputSet::create((dir_ / "render").string(), "report.json");
  ASSERT_FALSE(set.ok());
  EXPECT_NE(set.error().message.find("not a directory"), std::string::npos) << set.error().message;
}

}  // namespace
}  // namespace media
