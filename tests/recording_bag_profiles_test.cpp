// Field-name profiles: each writes the field names its consumer expects, and reading a bag with the
// same profile gives back the carried fields exactly and the derived ones consistently.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/support/recording_streams.hpp"
#include "recording/bag_writer.hpp"
#include "recording/field_profiles.hpp"
#include "sim/error.hpp"

namespace raydar {
namespace {

std::vector<RadarPoint> all_points(const testing::Synthetic& s) {
  std::vector<RadarPoint> p;
  for (const auto& scan : s.scans) p.insert(p.end(), scan.points.begin(), scan.points.end());
  return p;
}

// Writes the synthetic stream with `profile` (bag only) and returns the bag path.
std::filesystem::path write_bag(const testing::Synthetic& s, const std::string& profile) {
  const auto dir = testing::fresh_dir("profile_" + profile);
  DatasetOptions o;
  o.files = false;
  o.profile = profile;
  DatasetWriter w(dir, o, s.calibration);
  testing::write_synthetic(w, s);
  w.finish();
  return dir / "dataset.bag";
}

std::vector<RadarPoint> read_points(const std::filesystem::path& bag, const SourceOptions& o) {
  auto src = MeasurementSource::open(bag, o);
  std::vector<RadarPoint> points;
  MeasurementEvent ev;
  while (src->next(ev))
    if (ev.kind == MeasurementEvent::Kind::radar) points.insert(points.end(), ev.scan.points.begin(), ev.scan.points.end());
  return points;
}

// "name:offset:datatype …" of the first cloud of each bag, one line per bag, read by python3-rosbag.
std::string python_fields(const std::vector<std::filesystem::path>& bags) {
  std::string cmd = testing::system_python() +
                    " -c \"import rosbag,sys\nfor b in sys.argv[1:]:\n for _, m, _ in rosbag.Bag(b).read_messages(topics=['/radar/points']):\n"
                    "  print(' '.join('%s:%d:%d' % (f.name, f.offset, f.datatype) for f in m.fields)); break\"";
  for (const auto& b : bags) cmd += " " + b.string();
  return testing::run_command(cmd);
}

TEST(FieldProfiles, EachProfileWritesTheFieldNamesItsConsumerReads) {
  const auto s = testing::make_synthetic(0.2);
  const std::pair<const char*, const char*> cases[] = {
      {"raydar", "x:0:7 y:4:7 z:8:7 doppler:12:7 snr_db:16:7 power:20:7 range:24:7 azimuth:28:7 elevation:32:7\n"},
      {"reve", "x:0:7 y:4:7 z:8:7 snr_db:12:7 v_doppler_mps:16:7 noise_db:20:7 range:24:7\n"},
      {"hugin", "x:0:7 y:4:7 z:8:7 range:12:7 elevation:16:7 azimuth:20:7 power:24:7 doppler:28:7\n"},
      {"4dradarslam", "x:0:7 y:4:7 z:8:7 intensity:12:7 doppler:16:7\n"},
  };
  std::vector<std::filesystem::path> bags;
  std::string want;
  for (const auto& [profile, fields] : cases) {
    bags.push_back(write_bag(s, profile));
    want += fields;
  }
  EXPECT_EQ(python_fields(bags), want);
  for (const auto& b : bags) std::filesystem::remove_all(b.parent_path());
}

TEST(FieldProfiles, CarriedFieldsRoundTripExactlyAndMissingOnesAreDerived) {
  const auto s = testing::make_synthetic(0.5);
  const auto want = all_points(s);
  for (const std::string& profile : field_profile_names()) {
    const auto bag = write_bag(s, profile);
    SourceOptions o;
    o.profile = profile;
    const auto got = read_points(bag, o);
    ASSERT_EQ(got.size(), want.size()) << profile;
    const FieldProfile& fp = field_profile(profile);
    for (std::size_t i = 0; i < got.size(); ++i) {
      const RadarPoint &a = got[i], &b = want[i];
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.z, b.z);
      EXPECT_EQ(a.doppler, b.doppler);
      // Derived geometry: the synthetic points are consistent, so the reader's values agree to float rounding.
      EXPECT_NEAR(a.range, b.range, 4e-6f * b.range) << profile;
      EXPECT_NEAR(a.azimuth, b.azimuth, 2e-6f) << profile;
      EXPECT_NEAR(a.elevation, b.elevation, 2e-6f) << profile;
      if (fp.find(PointQuantity::range)) {
        EXPECT_EQ(a.range, b.range) << profile;
      }
      if (profile == "raydar") {
        EXPECT_TRUE(testing::same_bits(a, b));
      }
      if (profile == "reve") {
        EXPECT_EQ(a.snr_db, b.snr_db);
        EXPECT_NEAR(a.power, b.power, 1e-4f) << "power = noise_db + snr_db";
      }
      if (profile == "hugin" || profile == "4dradarslam") {
        EXPECT_EQ(a.power, b.power);
        EXPECT_EQ(a.snr_db, b.power) << "without an SNR field, power stands in (Kubelka's reve fork)";
      }
      if (profile == "hugin") {
        EXPECT_EQ(a.azimuth, b.azimuth);
        EXPECT_EQ(a.elevation, b.elevation);
      }
    }
    std::filesystem::remove_all(bag.parent_path());
  }
}

TEST(FieldProfiles, RenamedQuantityIsWrittenAndReadUnderItsNewName) {
  FieldProfile p = with_field_names(field_profile("hugin"), {{"doppler", "rdot"}, {"snr_db", "snr"}});
  std::vector<std::string> names;
  for (const auto& f : p.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "range", "elevation", "azimuth", "power", "rdot", "snr"}));
  EXPECT_THROW(with_field_names(field_profile("raydar"), {{"doppler", "x"}}), UsageError);

  // Encode with the renamed profile, decode with a decoder bound by the same renames.
  const auto s = testing::make_synthetic(0.2);
  const auto pts = all_points(s);
  std::vector<std::uint8_t> bytes(pts.size() * point_step(p));
  encode_points(p, pts, bytes);
  CloudLayout layout;
  for (std::size_t i = 0; i < p.fields.size(); ++i) layout.fields.push_back({p.fields[i].name, static_cast<std::uint32_t>(4 * i), 7});
  layout.point_step = point_step(p);
  layout.width = static_cast<std::uint32_t>(pts.size());
  layout.row_step = layout.point_step * layout.width;
  std::vector<RadarPoint> back;
  CloudDecoder(p, layout, "test").decode(layout, bytes, back);
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_TRUE(testing::same_bits(back[i], pts[i])) << i;
  // The plain hugin profile does not find `rdot`'s Doppler.
  EXPECT_THROW(CloudDecoder(field_profile("hugin"), layout, "test"), DataError);
}

TEST(CloudDecoder, ReadsOtherDatatypesAndRowPadding) {
  // Two rows of two points; x,y,z float64, doppler int16, power uint8, 4 bytes padding per row.
  CloudLayout layout;
  layout.fields = {{"x", 0, 8}, {"y", 8, 8}, {"z", 16, 8}, {"doppler", 24, 3}, {"intensity", 26, 2}};
  layout.point_step = 27;
  layout.width = 2;
  layout.height = 2;
  layout.row_step = 2 * 27 + 4;
  std::vector<std::uint8_t> data(layout.row_step * 2, 0xEE);
  for (int k = 0; k < 4; ++k) {
    std::uint8_t* p = data.data() + (k / 2) * layout.row_step + (k % 2) * layout.point_step;
    const double xyz[3] = {3.0 + k, 4.0, 0.0};
    std::memcpy(p, xyz, sizeof xyz);
    const std::int16_t d = static_cast<std::int16_t>(-2 * k);
    std::memcpy(p + 24, &d, 2);
    p[26] = static_cast<std::uint8_t>(10 * k);
  }
  std::vector<RadarPoint> pts;
  CloudDecoder(field_profile("4dradarslam"), layout, "test").decode(layout, data, pts);
  ASSERT_EQ(pts.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(pts[k].x, 3.0f + k);
    EXPECT_EQ(pts[k].doppler, -2.0f * k);
    EXPECT_EQ(pts[k].power, 10.0f * k);
    EXPECT_EQ(pts[k].snr_db, 10.0f * k);
    EXPECT_FLOAT_EQ(pts[k].range, std::hypot(3.0f + k, 4.0f));
    EXPECT_FLOAT_EQ(pts[k].azimuth, std::atan2(4.0f, 3.0f + k));
    EXPECT_EQ(pts[k].elevation, 0.0f);
  }
  // Fewer bytes than the layout claims: a DataError, not a read past the end.
  data.resize(data.size() - 1);
  EXPECT_THROW(CloudDecoder(field_profile("4dradarslam"), layout, "test").decode(layout, data, pts), DataError);
  layout.is_bigendian = true;
  EXPECT_THROW(CloudDecoder(field_profile("4dradarslam"), layout, "test"), DataError);
}

TEST(BagWriter, OutOfOrderRecordTimeIsRefused) {
  const auto dir = testing::fresh_dir("bag_order");
  std::filesystem::create_directories(dir);
  {
    BagWriter w(dir / "x.bag", BagWriterOptions{}, Calibration{});
    ImuSample a;
    a.arrival = 2.0;
    w.write_imu(a);
    a.arrival = 1.0;
    EXPECT_THROW(w.write_imu(a), DataError);
    w.close();
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "x.bag"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bag.partial"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace raydar
