// Board profiles: the shipped board/*.json load and fit their boards, a
// profile sets what it says in the documented precedence, and every mistake
// in a profile is an error naming the file and the key.
#include "app/options/board_profile.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "app/options/byte_size.h"
#include "app/options/config_fields.h"
#include "../source_dir.h"

namespace fs = std::filesystem;
using rbpf::BoardProfile;
using rbpf::SlamConfig;

namespace {

std::string board_dir() { return rbpf::test::source_dir() + "/board"; }

// A scratch directory with profile files written by the test.
class BoardDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rbpf_board_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / (name + ".json");
    std::ofstream(p) << text;
    return p.string();
  }
  // A valid profile with one key replaced (or removed when value is empty).
  std::string profile_with(const std::string& key, const std::string& value) {
    nlohmann::json j = {{"cores", 2},           {"hardware_threads", 4},
                        {"ram_bytes", "1GiB"},  {"memory_budget_bytes", 600 << 20},
                        {"default_particles", 20}, {"max_particles", 50},
                        {"threads", 2},         {"config", {{"sigma", 0.04}}}};
    if (value.empty()) j.erase(key);
    else j[key] = nlohmann::json::parse(value);
    return j.dump();
  }
  // The message of the error load_board_profile throws for this text.
  std::string error_for(const std::string& text) {
    const std::string path = write("bad", text);
    try {
      rbpf::load_board_profile(path, "");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for " << text;
    return "";
  }
  fs::path dir_;
};

TEST(BoardProfile, ShippedProfilesLoadAndFitTheirBoards) {
  const auto names = rbpf::list_boards(board_dir());
  ASSERT_EQ(names, (std::vector<std::string>{"eeepc-1015", "odroid-x2", "raspberry-pi-4"}));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const BoardProfile b = rbpf::load_board_profile(name, board_dir());
    EXPECT_EQ(b.name, name);
    EXPECT_FALSE(b.description.empty());
    EXPECT_LT(b.memory_budget_bytes, b.ram_bytes);  // room left for the OS
    EXPECT_GE(b.threads, 1);
    EXPECT_LE(b.threads, b.hardware_threads);
    SlamConfig c;
    rbpf::apply_board_profile(b, c);
    EXPECT_TRUE(c.validate().empty());
  }
}

TEST(BoardProfile, OdroidX2IsFourCoresTwoGigabytes) {
  const BoardProfile b = rbpf::load_board_profile("odroid-x2", board_dir());
  EXPECT_EQ(b.arch, "armhf");
  EXPECT_EQ(b.cores, 4);
  EXPECT_EQ(b.threads, 4);
  EXPECT_EQ(b.ram_bytes, 2ull << 30);
  EXPECT_EQ(b.memory_budget_bytes, 1200ull << 20);  // "1200MiB"
  EXPECT_EQ(b.max_particles, 150);
}

TEST(BoardProfile, EeePcUsesItsPhysicalCoresNotItsHyperThreads) {
  const BoardProfile b = rbpf::load_board_profile("eeepc-1015", board_dir());
  EXPECT_EQ(b.cores, 2);
  EXPECT_EQ(b.hardware_threads, 4);
  EXPECT_EQ(b.threads, 2);
}

TEST_F(BoardDir, ApplySetsThreadsParticlesBudgetAndOverrides) {
  const std::string path = write("mini", profile_with("threads", "3"));
  const BoardProfile b = rbpf::load_board_profile(path, "");
  EXPECT_EQ(b.name, "mini");  // no "name": the file's stem
  SlamConfig c;
  c.seed = 7;
  rbpf::apply_board_profile(b, c);
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.particles, 20);
  EXPECT_EQ(c.memory_budget_bytes, 600ull << 20);
  EXPECT_DOUBLE_EQ(c.sigma, 0.04);
  EXPECT_EQ(c.seed, 7u);  // untouched
}

TEST_F(BoardDir, ParticlesAreCappedAtTheMaximum) {
  BoardProfile b;
  b.default_particles = 500;  // a hand-made profile; files must have default <= max
  b.max_particles = 150;
  SlamConfig c;
  rbpf::apply_board_profile(b, c);
  EXPECT_EQ(c.particles, 150);
}

// defaults < config file < board profile < --set (< --particles etc., in cmd_map)
TEST_F(BoardDir, ProfileOverridesTheConfigFileAndSetOverridesTheProfile) {
  const BoardProfile b = rbpf::load_board_profile(write("p", profile_with("threads", "2")), "");
  SlamConfig c;
  rbpf::apply_config_json({{"particles", 80}, {"sigma", 0.09}, {"lskip", 2}}, c, "file");
  rbpf::apply_board_profile(b, c);
  EXPECT_EQ(c.particles, 20);
  EXPECT_DOUBLE_EQ(c.sigma, 0.04);
  EXPECT_EQ(c.lskip, 2);  // not in the profile: the file's value stays
  rbpf::apply_config_assignment("sigma=0.07", c);
  EXPECT_DOUBLE_EQ(c.sigma, 0.07);
}

TEST_F(BoardDir, NameResolvesInTheBoardDirectory) {
  write("alpha", profile_with("threads", "1"));
  write("beta", profile_with("threads", "2"));
  EXPECT_EQ(rbpf::load_board_profile("beta", dir_.string()).threads, 2);
  try {
    rbpf::load_board_profile("gamma", dir_.string());
    FAIL() << "no error for an unknown board";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown board 'gamma'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("known: alpha, beta"), std::string::npos) << msg;
  }
}

TEST_F(BoardDir, NameWithoutABoardDirectorySaysWhereItLooked) {
  try {
    rbpf::load_board_profile("odroid-x2", "");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("RBPF_BOARD_DIR"), std::string::npos) << e.what();
  }
}

TEST_F(BoardDir, ErrorsNameTheFileAndTheKey) {
  struct Case { std::string key, value, expect; };
  const Case cases[] = {
      {"cores", "", "missing 'cores'"},
      {"threads", "\"four\"", "'threads' must be a non-negative integer"},
      {"ram_bytes", "\"2 lots\"", "'ram_bytes':"},
      {"ram_bytes", "-5", "'ram_bytes' must be a byte count"},
      {"memory_budget_bytes", "\"2GiB\"", "'memory_budget_bytes' must be > 0 and <= 'ram_bytes'"},
      {"threads", "8", "'threads' must be <= 'hardware_threads'"},
      {"hardware_threads", "1", "'hardware_threads' must be >= 'cores'"},
      {"max_particles", "10", "'max_particles' must be >= 'default_particles'"},
      {"default_particles", "0", "'default_particles' must be >= 1"},
      {"config", "[1]", "'config' must be an object"},
      {"config", "{\"threads\": 2}", "'config' must not set 'threads'"},
      {"config", "{\"bogus\": 1}", "unknown parameter 'bogus'"},
      {"config", "{\"sigma\": -1}", "invalid configuration: sigma"},
      {"cpus", "4", "unknown key 'cpus'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key + "=" + c.value);
    const std::string msg = error_for(profile_with(c.key, c.value));
    EXPECT_NE(msg.find((dir_ / "bad.json").string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
  }
  EXPECT_NE(error_for("{ not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error_for("[]").find("expected a JSON object"), std::string::npos);
}

TEST_F(BoardDir, DescribeNamesWhatWasApplied) {
  const BoardProfile b = rbpf::load_board_profile(write("desc", profile_with("threads", "2")), "");
  const std::string line = rbpf::describe_board_profile(b);
  EXPECT_NE(line.find("board desc"), std::string::npos) << line;
  EXPECT_NE(line.find("2 threads, 20 particles (max 50)"), std::string::npos) << line;
  EXPECT_NE(line.find("\"sigma\":0.04"), std::string::npos) << line;
}

TEST_F(BoardDir, BoardDirectoryComesFromTheEnvironmentFirst) {
  ::setenv("RBPF_BOARD_DIR", dir_.c_str(), 1);
  EXPECT_EQ(rbpf::find_board_dir(), dir_.string());
  const auto candidates = rbpf::board_dir_candidates();
  ::unsetenv("RBPF_BOARD_DIR");
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(candidates[0], dir_.string());
  EXPECT_NE(candidates[1].find("share/rbpf-slam/board"), std::string::npos) << candidates[1];
  // Without the variable a binary in a build tree finds the source's board/.
  EXPECT_EQ(rbpf::find_board_dir(), board_dir());
}

// Found by the fuzz targets (tests/fuzz/regressions/): a JSON number too large
// for a double ("1e999") made nlohmann throw out_of_range, not parse_error, and
// it escaped as a bare json exception instead of an error naming the file.
TEST_F(BoardDir, NumberOverflowIsAnErrorNamingTheFile) {
  const std::string msg = error_for("{\"cores\": 1e999}");
  EXPECT_NE(msg.find((dir_ / "bad.json").string() + ": not valid JSON"), std::string::npos) << msg;
  const std::string config = write("config", "{\"sigma\": -1e999}");
  SlamConfig c;
  try {
    rbpf::apply_config_file(config, c);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(config + ": not valid JSON", 0), 0u) << e.what();
  }
  try {
    rbpf::apply_config_assignment("sigma=1e999", c);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--set: value of 'sigma'"), std::string::npos) << e.what();
  }
}

// A directory or an unreadable file given as a profile or a config file is an
// error naming it (it was "basic_filebuf::underflow error reading the file").
TEST_F(BoardDir, DirectoryOrUnreadableFileIsNamed) {
  const auto error_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  };
  SlamConfig c;
  const std::string dir = dir_.string();
  EXPECT_EQ(error_of([&] { rbpf::load_board_profile(dir + "/", ""); }), dir + "/: is a directory");
  fs::create_directories(dir_ / "sub.json");
  EXPECT_EQ(error_of([&] { rbpf::load_board_profile("sub", dir); }), (dir_ / "sub.json").string() + ": is a directory");
  EXPECT_EQ(error_of([&] { rbpf::apply_config_file(dir, c); }), dir + ": is a directory");
  // /proc/self/mem opens but its first page cannot be read.
  EXPECT_EQ(error_of([&] { rbpf::apply_config_file("/proc/self/mem", c); }).rfind("/proc/self/mem: cannot read config file: ", 0),
            0u);
  EXPECT_EQ(error_of([&] { rbpf::apply_config_file(dir + "/none.json", c); }),
            dir + "/none.json: cannot open config file: No such file or directory");
}

// Found by the byte_size fuzz target: strtod stops at a NUL, so "1\0GiB" (a
// board profile can hold "1\u0000GiB") was read as 1 byte.
TEST(ByteSize, NulByteIsNotASize) {
  EXPECT_EQ(rbpf::parse_byte_size("1GiB"), 1ull << 30);
  EXPECT_THROW(rbpf::parse_byte_size(std::string("1\0GiB", 5)), std::invalid_argument);
  EXPECT_THROW(rbpf::parse_byte_size(std::string("64KiB\0", 6)), std::invalid_argument);
}

}  // namespace
