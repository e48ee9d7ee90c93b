// How `ipbench render` writes its files: checked and locked before the runs and the frames (a read-only folder
// fails at once), each written to a temporary name beside it and renamed; a full disk is exit code 3 naming the
// final path, with no temporary file left.
#include <gtest/gtest.h>

#include <filesystem>

#include "mounts.hpp"
#include "run_binary.hpp"

namespace fs = std::filesystem;

namespace {

using ipbench::test::ScratchMount;
using ipbench::test::tree;

ipbench::test::CommandResult run(const std::string& args) {
  return ipbench::test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(IPBENCH_BIN) + " " + args);
}

const std::string kTwo = std::string(IPBENCH_SOURCE_DIR) + "/tests/render/data/two.yaml";

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(IPBENCH_TEST_TMP) / "outputs" / name;
  ipbench::test::remove_tree(d);  // also detaches a tmpfs left by a killed run of the test
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(RenderOutputs, AReadOnlyFolderIsRefusedBeforeRendering) {
  const fs::path dir = fresh("read_only");
  ScratchMount ro(dir / "ro", "64k", true);
  if (!ro.error().empty()) GTEST_SKIP() << ro.error();
  const fs::path out = dir / "ro" / "v.mp4";
  const auto r = run("render " + kTwo + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.out;
  // The only line: no run summaries, no frames.
  EXPECT_EQ(r.out, "ipbench: error: " + out.string() + ": cannot write in " + (dir / "ro").string() +
                       ": Read-only file system\n");
}

TEST(RenderOutputs, AFullDiskIsExitThreeNamingTheFinalFileAndLeavesNoTemporaryFile) {
  const fs::path dir = fresh("full");
  {  // The MP4 (about 36 kB) does not fit.
    ScratchMount tiny(dir / "tiny", "16k");
    if (!tiny.error().empty()) GTEST_SKIP() << tiny.error();
    const auto r = run("render " + kTwo + " --out " + (dir / "tiny" / "v.mp4").string());
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("ipbench: error: " + (dir / "tiny" / "v.mp4").string() +
                         ": cannot write: No space left on device\n"),
              std::string::npos)
        << r.out;
    EXPECT_TRUE(tree(dir / "tiny").empty()) << ::testing::PrintToString(tree(dir / "tiny"));
  }
  {  // The MP4 and its JSON fit, the GIF preview (about 130 kB) does not: they are written, it is not.
    ScratchMount tiny(dir / "tiny", "64k");
    const auto r = run("render " + kTwo + " --out " + (dir / "tiny" / "v.mp4").string() + " --gif " +
                       (dir / "tiny" / "v.gif").string());
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("ipbench: error: " + (dir / "tiny" / "v.gif").string() +
                         ": cannot write: No space left on device\n"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(tree(dir / "tiny"), (std::vector<std::string>{"v.json", "v.mp4"}));
  }
}
