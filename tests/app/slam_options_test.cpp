// The command-line filter options: a flag that is given is used or rejected
// with its name, never ignored; seeds cover uint64 exactly; memory sizes.
#include "app/options/slam_options.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "app/options/byte_size.h"

using rbpf::SlamOptions;

namespace {

// build_config's error text, or "" when it accepts the options.
std::string config_error(const SlamOptions& o) {
  try {
    rbpf::build_config(o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SlamOptions, NegativeCountsAreErrorsNamingTheFlag) {
  SlamOptions o;
  o.particles = -5;
  EXPECT_NE(config_error(o).find("--particles must not be negative, got -5"), std::string::npos) << config_error(o);
  o = {};
  o.threads = -3;
  EXPECT_NE(config_error(o).find("--threads must not be negative, got -3"), std::string::npos) << config_error(o);
  o = {};
  o.seed = "-7";
  EXPECT_NE(config_error(o).find("--seed must be an integer from 0 to"), std::string::npos) << config_error(o);
}

TEST(SlamOptions, GivenValuesAreUsed) {
  SlamOptions o;
  o.particles = 12;
  o.threads = 0;
  o.seed = "18446744073709551615";
  const rbpf::SlamConfig c = rbpf::build_config(o);
  EXPECT_EQ(c.particles, 12);
  EXPECT_EQ(c.threads, 0);
  EXPECT_EQ(c.seed, std::numeric_limits<uint64_t>::max());
}

TEST(SlamOptions, SeedCoversUint64Exactly) {
  EXPECT_EQ(rbpf::parse_seed("0", "--seed"), 0u);
  EXPECT_EQ(rbpf::parse_seed("9223372036854775808", "--seed"), 9223372036854775808ull);
  EXPECT_EQ(rbpf::parse_seed("18446744073709551615", "--seed"), std::numeric_limits<uint64_t>::max());
  for (const char* bad : {"18446744073709551616", "99999999999999999999", "-1", "", "1.5", "1e3", " 1", "0x10"}) {
    try {
      rbpf::parse_seed(bad, "--seed");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("--seed must be an integer from 0 to 18446744073709551615, got '" +
                                           std::string(bad) + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SlamOptions, MemoryBudgetUnderOneByteIsAnError) {
  EXPECT_THROW(rbpf::parse_byte_size("0.5B"), std::invalid_argument);
  EXPECT_THROW(rbpf::parse_byte_size("1e-10GiB"), std::invalid_argument);
  EXPECT_EQ(rbpf::parse_byte_size("0"), 0u);
  EXPECT_EQ(rbpf::parse_byte_size("1.5B"), 1u);
  SlamOptions o;
  o.memory_budget = "0.5B";
  EXPECT_NE(config_error(o).find("--memory-budget '0.5B' is less than one byte"), std::string::npos)
      << config_error(o);
}

}  // namespace
