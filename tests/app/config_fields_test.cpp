// The parameter table (core/slam_config.h) as the config readers see it:
// names are unique, the defaults are inside their ranges, JSON round-trips,
// the gmapping preset sets what the table says, and docs/design/parameters.md
// is the table.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "../source_dir.h"
#include "app/options/config_fields.h"
#include "core/slam_config.h"

namespace rbpf {
namespace {

TEST(ConfigFieldsTest, NamesAreUniqueAndDefaultsInRange) {
  std::set<std::string> names;
  const SlamConfig defaults;
  for (const ConfigField& f : config_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name << " twice";
    if (f.range) {
      EXPECT_TRUE(f.range->contains(config_value(f, defaults))) << f.name;
    }
  }
  EXPECT_TRUE(defaults.validate().empty());
}

TEST(ConfigFieldsTest, RangesByHand) {
  const ConfigField* ratio = find_config_field("occupied_threshold");  // (0, 1)
  ASSERT_NE(nullptr, ratio);
  EXPECT_FALSE(ratio->range->contains(0.0));
  EXPECT_TRUE(ratio->range->contains(0.5));
  EXPECT_FALSE(ratio->range->contains(1.0));
  const ConfigField* sigma = find_config_field("sigma");  // > 0, finite
  EXPECT_FALSE(sigma->range->contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(sigma->range->contains(std::nan("")));
  EXPECT_TRUE(sigma->range->contains(1e300));
  EXPECT_EQ(nullptr, find_config_field("linear_range_m"));  // one name: llsamplerange
}

TEST(ConfigFieldsTest, ValidateNamesTheFieldAndItsRule) {
  SlamConfig c;
  c.delta_m = 2.0;
  EXPECT_EQ(std::vector<std::string>{"delta_m must be in [0.005, 1] m, got 2"}, c.validate());
  c = SlamConfig{};
  c.loop_blur_m = 5.0;  // beyond 10 x loop_resolution_m = 1
  EXPECT_EQ(std::vector<std::string>{"loop_blur_m must be in (0, 10 x loop_resolution_m], got 5"}, c.validate());
}

TEST(ConfigFieldsTest, JsonRoundTripsEveryField) {
  SlamConfig c;
  c.sigma = 0.07;
  c.llsamplerange = 0.02;
  c.loop_max_evaluations = 123;
  c.tracking_guard = false;
  SlamConfig back;
  apply_config_json(config_to_json(c), back, "test");
  EXPECT_EQ(config_to_json(c), config_to_json(back));
  EXPECT_EQ(0.07, back.sigma);
  EXPECT_EQ(0.02, back.llsamplerange);
  EXPECT_EQ(123u, back.loop_max_evaluations);
}

TEST(ConfigFieldsTest, GmappingPresetSetsTheTablesColumn) {
  SlamConfig c;
  c.sigma = 1.0;
  c.loop_closure = true;
  c.guard_linear_m = 0.3;  // no gmapping value: left as it is
  apply_preset("gmapping", c);
  EXPECT_EQ(0.05, c.sigma);
  EXPECT_FALSE(c.loop_closure);
  EXPECT_FALSE(c.tracking_guard);
  EXPECT_EQ(0, c.refine_rounds);
  EXPECT_EQ(0.0, c.no_return_free_range_m);
  EXPECT_EQ(0.3, c.guard_linear_m);
  EXPECT_THROW(apply_preset("cartographer", c), std::invalid_argument);
}

TEST(ConfigFieldsTest, DocsParameterListIsTheTable) {
  const std::string path = rbpf::test::source_dir() + "/docs/design/parameters.md";
  const std::string expected = config_fields_markdown();
  if (std::getenv("RBPF_WRITE_DOCS")) std::ofstream(path) << expected;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(expected, text.str()) << path << " differs from the table: RBPF_WRITE_DOCS=1 " << "rewrites it";
}

}  // namespace
}  // namespace rbpf
