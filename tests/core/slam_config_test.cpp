// SlamConfig::validate: the defaults are clean, every bad value gives a message
// that names its field (and the value), boundary values are accepted.
#include "core/slam_config.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace rbpf {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadValue {
  const char* field;
  std::function<void(SlamConfig&)> set;
  const char* shown;  // how the value appears in the message
  size_t messages = 1;  // a value can break a second, coupled rule
};

TEST(SlamConfigTest, DefaultsAreValid) {
  const SlamConfig c;
  EXPECT_TRUE(c.validate().empty());
  // GMapping's ROS defaults.
  EXPECT_EQ(30, c.particles);
  EXPECT_EQ(0.05, c.delta_m);
  EXPECT_EQ(0.5, c.resample_threshold);
  EXPECT_EQ(3.0, c.ogain);
}

TEST(SlamConfigTest, EachBadValueIsReportedByName) {
  const std::vector<BadValue> cases = {
      {"particles", [](SlamConfig& c) { c.particles = 0; }, "0"},
      {"particles", [](SlamConfig& c) { c.particles = 100001; }, "100001"},
      {"threads", [](SlamConfig& c) { c.threads = -1; }, "-1"},
      // max_range 0 also leaves min_range (0) not below it: two messages.
      {"max_range_m", [](SlamConfig& c) { c.max_range_m = 0.0; }, "0", 2},
      {"max_range_m", [](SlamConfig& c) { c.max_range_m = kInf; }, "inf"},
      // NaN and -1 also leave min_range_m not below it.
      {"usable_range_m", [](SlamConfig& c) { c.usable_range_m = kNaN; }, "nan", 2},
      {"usable_range_m", [](SlamConfig& c) { c.usable_range_m = -1.0; }, "-1", 2},
      {"min_range_m", [](SlamConfig& c) { c.min_range_m = -0.5; }, "-0.5"},
      {"min_range_m", [](SlamConfig& c) { c.min_range_m = 50.0; }, "50"},  // == max_range_m
      {"linear_update_m", [](SlamConfig& c) { c.linear_update_m = -1.0; }, "-1"},
      {"angular_update_rad", [](SlamConfig& c) { c.angular_update_rad = kNaN; }, "nan"},
      {"temporal_update_s", [](SlamConfig& c) { c.temporal_update_s = kInf; }, "inf"},
      {"srr", [](SlamConfig& c) { c.srr = -0.1; }, "-0.1"},
      {"srt", [](SlamConfig& c) { c.srt = kNaN; }, "nan"},
      {"str", [](SlamConfig& c) { c.str = -1.0; }, "-1"},
      {"stt", [](SlamConfig& c) { c.stt = kInf; }, "inf"},
      {"sigma", [](SlamConfig& c) { c.sigma = kNaN; }, "nan"},
      {"sigma", [](SlamConfig& c) { c.sigma = 0.0; }, "0"},
      {"kernel_size", [](SlamConfig& c) { c.kernel_size = -1; }, "-1"},
      {"kernel_size", [](SlamConfig& c) { c.kernel_size = 11; }, "11"},
      {"lstep_m", [](SlamConfig& c) { c.lstep_m = 0.0; }, "0"},
      {"astep_rad", [](SlamConfig& c) { c.astep_rad = -0.05; }, "-0.05"},
      {"iterations", [](SlamConfig& c) { c.iterations = -1; }, "-1"},
      {"iterations", [](SlamConfig& c) { c.iterations = 51; }, "51"},
      {"lsigma", [](SlamConfig& c) { c.lsigma = 0.0; }, "0"},
      {"ogain", [](SlamConfig& c) { c.ogain = kInf; }, "inf"},
      {"ogain_particles", [](SlamConfig& c) { c.ogain_particles = -1; }, "-1"},
      {"lskip", [](SlamConfig& c) { c.lskip = -1; }, "-1"},
      {"minimum_score", [](SlamConfig& c) { c.minimum_score = kNaN; }, "nan"},
      {"resample_threshold", [](SlamConfig& c) { c.resample_threshold = 2.0; }, "2"},
      {"resample_threshold", [](SlamConfig& c) { c.resample_threshold = -0.1; }, "-0.1"},
      {"resample_threshold", [](SlamConfig& c) { c.resample_threshold = kNaN; }, "nan"},
      {"delta_m", [](SlamConfig& c) { c.delta_m = 0.0; }, "0"},
      {"delta_m", [](SlamConfig& c) { c.delta_m = 0.001; }, "0.001"},
      {"delta_m", [](SlamConfig& c) { c.delta_m = 2.0; }, "2"},
      {"delta_m", [](SlamConfig& c) { c.delta_m = kNaN; }, "nan"},
      {"occupied_threshold", [](SlamConfig& c) { c.occupied_threshold = 0.0; }, "0"},
      {"occupied_threshold", [](SlamConfig& c) { c.occupied_threshold = 1.0; }, "1"},
      // Upper bounds: beyond them poses and endpoints leave what the grid indexes.
      {"max_range_m", [](SlamConfig& c) { c.max_range_m = 1e31; }, "1e+31"},
      {"usable_range_m", [](SlamConfig& c) { c.usable_range_m = 1001.0; }, "1001"},
      {"min_range_m", [](SlamConfig& c) { c.min_range_m = 20.0; c.usable_range_m = 20.0; }, "20"},
      {"max_odometry_jump_m", [](SlamConfig& c) { c.max_odometry_jump_m = 2000.0; }, "2000"},
      {"srr", [](SlamConfig& c) { c.srr = 1e9; }, "1e+09"},
      {"stt", [](SlamConfig& c) { c.stt = 10.5; }, "10.5"},
      {"lstep_m", [](SlamConfig& c) { c.lstep_m = 2.0; }, "2"},
      {"astep_rad", [](SlamConfig& c) { c.astep_rad = 4.0; }, "4"},
  };
  for (const BadValue& bad : cases) {
    SlamConfig c;
    bad.set(c);
    const std::vector<std::string> errors = c.validate();
    SCOPED_TRACE(std::string(bad.field) + " = " + bad.shown);
    ASSERT_EQ(bad.messages, errors.size()) << (errors.empty() ? "" : errors[0]);
    // "<field> must be <rule>, got <value>"
    EXPECT_EQ(0u, errors[0].find(std::string(bad.field) + " must be ")) << errors[0];
    EXPECT_NE(std::string::npos, errors[0].find(std::string("got ") + bad.shown)) << errors[0];
  }
}

TEST(SlamConfigTest, MessageWording) {
  SlamConfig c;
  c.particles = 0;
  EXPECT_EQ(std::vector<std::string>{"particles must be in [1, 100000], got 0"}, c.validate());
}

TEST(SlamConfigTest, EveryBadValueIsReportedAtOnce) {
  SlamConfig c;
  c.particles = 0;
  c.sigma = kNaN;
  c.resample_threshold = 2.0;
  c.delta_m = 0.0;
  c.srr = -0.1;
  const std::vector<std::string> errors = c.validate();
  ASSERT_EQ(5u, errors.size());
  const char* fields[] = {"particles", "srr", "sigma", "resample_threshold", "delta_m"};
  for (const char* f : fields) {
    bool found = false;
    for (const std::string& e : errors) found = found || e.rfind(std::string(f) + " ", 0) == 0;
    EXPECT_TRUE(found) << f;
  }
}

TEST(SlamConfigTest, BoundaryValuesAreValid) {
  const std::vector<std::function<void(SlamConfig&)>> edges = {
      [](SlamConfig& c) { c.particles = 1; },
      [](SlamConfig& c) { c.particles = 100000; },
      [](SlamConfig& c) { c.threads = 1024; },
      [](SlamConfig& c) { c.linear_update_m = 0.0; },
      [](SlamConfig& c) { c.angular_update_rad = 0.0; },
      [](SlamConfig& c) { c.temporal_update_s = -1.0; },
      [](SlamConfig& c) { c.temporal_update_s = 0.0; },
      [](SlamConfig& c) { c.srr = c.srt = c.str = c.stt = 0.0; },
      [](SlamConfig& c) { c.kernel_size = 0; },
      [](SlamConfig& c) { c.kernel_size = 10; },
      [](SlamConfig& c) { c.iterations = 0; },
      [](SlamConfig& c) { c.iterations = 50; },
      [](SlamConfig& c) { c.resample_threshold = 0.0; },
      [](SlamConfig& c) { c.resample_threshold = 1.0; },
      [](SlamConfig& c) { c.delta_m = 0.005; },
      [](SlamConfig& c) { c.delta_m = 1.0; },
      [](SlamConfig& c) { c.minimum_score = -5.0; },
      [](SlamConfig& c) { c.usable_range_m = 1000.0; },  // above max: clipped, not an error
      [](SlamConfig& c) { c.min_range_m = 49.9; },
      [](SlamConfig& c) { c.max_range_m = 1000.0; },
      [](SlamConfig& c) { c.max_odometry_jump_m = 1000.0; },
      [](SlamConfig& c) { c.srr = c.srt = c.str = c.stt = 10.0; },
      [](SlamConfig& c) { c.lstep_m = 1.0; },
      [](SlamConfig& c) { c.astep_rad = 3.14159; },
  };
  for (size_t i = 0; i < edges.size(); ++i) {
    SlamConfig c;
    edges[i](c);
    const std::vector<std::string> errors = c.validate();
    EXPECT_TRUE(errors.empty()) << "case " << i << ": " << (errors.empty() ? "" : errors[0]);
  }
}

TEST(SlamConfigTest, TheGmappingPresetTurnsOffWhatGmappingDoesNotHave) {
  SlamConfig c;
  EXPECT_TRUE(c.loop_closure);
  EXPECT_TRUE(c.tracking_guard);
  EXPECT_EQ(5.0, c.no_return_free_range_m);
  apply_preset("gmapping", c);
  EXPECT_FALSE(c.loop_closure);
  EXPECT_FALSE(c.tracking_guard);
  EXPECT_EQ(0.0, c.no_return_free_range_m);  // GMapping skips readings beyond its max range
  EXPECT_TRUE(c.validate().empty());
  EXPECT_THROW(apply_preset("cartographer", c), std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
