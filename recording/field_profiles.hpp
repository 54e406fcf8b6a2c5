#pragma once
// Field-name profiles for /radar/points, so that a raydar bag feeds existing tools unchanged, and
// the codec between RadarPoint and a PointCloud2 byte layout (ROS-free, so it is testable alone).
//
//   profile       PointCloud2 fields (float32, in this order)                 for
//   raydar        x y z doppler snr_db power range azimuth elevation          this project (docs/CONVENTIONS.md)
//   reve          x y z snr_db v_doppler_mps noise_db range                   reve / ekf_rio ("rio" format)
//   hugin         x y z range elevation azimuth power doppler                 the study's Hugin bags, Kubelka's fork
//   4dradarslam   x y z intensity doppler                                     4DRadarSLAM (intensity = power)
//
// Only names change: coordinates stay in the radar frame R (x boresight, y left, z up) and Doppler
// stays a range rate, positive = receding, which is what all four consumers expect.
// noise_db is derived as power − snr_db (power = noise floor + SNR, both in dB).
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/measurements.hpp"

namespace raydar {

// What a PointCloud2 field carries, in RadarPoint terms.
enum class PointQuantity : std::uint8_t { x, y, z, doppler, snr_db, power, range, azimuth, elevation, noise_db };

std::string_view quantity_name(PointQuantity q);
// Parses a quantity name ("x", "doppler", "noise_db"...); UsageError listing the allowed names.
PointQuantity parse_quantity(std::string_view name);

struct ProfileField {
  std::string name;  // field name in the message
  PointQuantity quantity;
};

struct FieldProfile {
  std::string name;
  std::vector<ProfileField> fields;
  // The field that carries `q`, or nullptr.
  const ProfileField* find(PointQuantity q) const;
};

// A built-in profile by name; UsageError naming the allowed profiles.
const FieldProfile& field_profile(std::string_view name);
std::vector<std::string> field_profile_names();
// `profile` with some quantities carried by other field names: {"doppler": "rdot"} reads or
// writes the Doppler as field `rdot`; a quantity the profile lacks is added. UsageError on an
// unknown quantity or an empty field name.
FieldProfile with_field_names(FieldProfile profile, const std::map<std::string, std::string>& quantity_to_field);

// ---- encoding (writer side): every field float32, little-endian, packed in profile order ----
inline std::uint32_t point_step(const FieldProfile& p) { return static_cast<std::uint32_t>(4 * p.fields.size()); }
// Fills `out`, which must hold exactly points.size() * point_step(profile) bytes.
void encode_points(const FieldProfile& profile, std::span<const RadarPoint> points, std::span<std::uint8_t> out);

// ---- decoding (reader side): any PointCloud2 layout ----
// PointField datatypes, numbered as sensor_msgs/PointField defines them.
enum class FieldType : std::uint8_t { int8 = 1, uint8 = 2, int16 = 3, uint16 = 4, int32 = 5, uint32 = 6, float32 = 7, float64 = 8 };

struct FieldDesc {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 7;
};

struct CloudLayout {
  std::vector<FieldDesc> fields;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  bool is_bigendian = false;
};

// Binds a profile to one message layout once, then decodes clouds of that layout. Required: x, y,
// z and doppler. Quantities the profile does not carry are derived: range = |p|, azimuth =
// atan2(y, x), elevation = atan2(z, hypot(x, y)); power = noise_db + snr_db, else snr_db; snr_db =
// power − noise_db, else power (Kubelka's reve fork feeds Hugin's power as snr_db); 0 otherwise.
class CloudDecoder {
 public:
  // `where` names the source in errors ("run.bag: /radar/points"). DataError if a profile field is
  // missing from the layout (listing the fields present), has an unknown datatype or lies outside
  // point_step, or the cloud is big-endian.
  CloudDecoder(const FieldProfile& profile, const CloudLayout& layout, std::string where);
  // True if `layout` has the same fields as the bound one (then this decoder applies).
  bool matches(const CloudLayout& layout) const;
  // Decodes `data` (layout as bound, width/height/row_step from `layout`) into `points`.
  void decode(const CloudLayout& layout, std::span<const std::uint8_t> data, std::vector<RadarPoint>& points) const;

 private:
  struct Binding {
    std::uint32_t offset = 0;
    FieldType type = FieldType::float32;
    bool present = false;
  };
  Binding bind_[10];
  std::vector<FieldDesc> fields_;
  std::uint32_t point_step_ = 0;
  std::string where_;
};

}  // namespace raydar
