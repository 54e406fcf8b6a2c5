#include "recording/field_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sim/error.hpp"

namespace raydar {

namespace {

constexpr std::size_t kQuantities = 10;
constexpr std::string_view kQuantityNames[kQuantities] = {"x",     "y",     "z",       "doppler",   "snr_db",
                                                          "power", "range", "azimuth", "elevation", "noise_db"};

std::vector<FieldProfile> make_profiles() {
  using Q = PointQuantity;
  return {
      {"raydar",
       {{"x", Q::x}, {"y", Q::y}, {"z", Q::z}, {"doppler", Q::doppler}, {"snr_db", Q::snr_db}, {"power", Q::power},
        {"range", Q::range}, {"azimuth", Q::azimuth}, {"elevation", Q::elevation}}},
      {"reve",
       {{"x", Q::x}, {"y", Q::y}, {"z", Q::z}, {"snr_db", Q::snr_db}, {"v_doppler_mps", Q::doppler},
        {"noise_db", Q::noise_db}, {"range", Q::range}}},
      {"hugin",
       {{"x", Q::x}, {"y", Q::y}, {"z", Q::z}, {"range", Q::range}, {"elevation", Q::elevation},
        {"azimuth", Q::azimuth}, {"power", Q::power}, {"doppler", Q::doppler}}},
      {"4dradarslam", {{"x", Q::x}, {"y", Q::y}, {"z", Q::z}, {"intensity", Q::power}, {"doppler", Q::doppler}}},
  };
}

const std::vector<FieldProfile>& profiles() {
  static const std::vector<FieldProfile> all = make_profiles();
  return all;
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

float quantity_of(const RadarPoint& p, PointQuantity q) {
  switch (q) {
    case PointQuantity::x: return p.x;
    case PointQuantity::y: return p.y;
    case PointQuantity::z: return p.z;
    case PointQuantity::doppler: return p.doppler;
    case PointQuantity::snr_db: return p.snr_db;
    case PointQuantity::power: return p.power;
    case PointQuantity::range: return p.range;
    case PointQuantity::azimuth: return p.azimuth;
    case PointQuantity::elevation: return p.elevation;
    case PointQuantity::noise_db: return p.power - p.snr_db;
  }
  return 0.0f;
}

std::size_t type_size(FieldType t) {
  switch (t) {
    case FieldType::int8:
    case FieldType::uint8: return 1;
    case FieldType::int16:
    case FieldType::uint16: return 2;
    case FieldType::int32:
    case FieldType::uint32:
    case FieldType::float32: return 4;
    case FieldType::float64: return 8;
  }
  return 0;
}

template <class T>
float load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<float>(v);
}

float load_as_float(const std::uint8_t* p, FieldType t) {
  switch (t) {
    case FieldType::float32: return load<float>(p);
    case FieldType::float64: return load<double>(p);
    case FieldType::int8: return load<std::int8_t>(p);
    case FieldType::uint8: return load<std::uint8_t>(p);
    case FieldType::int16: return load<std::int16_t>(p);
    case FieldType::uint16: return load<std::uint16_t>(p);
    case FieldType::int32: return load<std::int32_t>(p);
    case FieldType::uint32: return load<std::uint32_t>(p);
  }
  return 0.0f;
}

}  // namespace

std::string_view quantity_name(PointQuantity q) { return kQuantityNames[static_cast<std::size_t>(q)]; }

PointQuantity parse_quantity(std::string_view name) {
  for (std::size_t i = 0; i < kQuantities; ++i)
    if (kQuantityNames[i] == name) return static_cast<PointQuantity>(i);
  std::vector<std::string> allowed(std::begin(kQuantityNames), std::end(kQuantityNames));
  throw UsageError("unknown point quantity '" + std::string(name) + "' (allowed: " + join(allowed) + ")");
}

const ProfileField* FieldProfile::find(PointQuantity q) const {
  for (const auto& f : fields)
    if (f.quantity == q) return &f;
  return nullptr;
}

const FieldProfile& field_profile(std::string_view name) {
  for (const auto& p : profiles())
    if (p.name == name) return p;
  throw UsageError("unknown field profile '" + std::string(name) + "' (allowed: " + join(field_profile_names()) + ")");
}

std::vector<std::string> field_profile_names() {
  std::vector<std::string> names;
  for (const auto& p : profiles()) names.push_back(p.name);
  return names;
}

FieldProfile with_field_names(FieldProfile profile, const std::map<std::string, std::string>& quantity_to_field) {
  for (const auto& [quantity, field] : quantity_to_field) {
    const PointQuantity q = parse_quantity(quantity);
    if (field.empty()) throw UsageError("field name for quantity '" + quantity + "' is empty");
    auto it = std::find_if(profile.fields.begin(), profile.fields.end(),
                           [&](const ProfileField& f) { return f.quantity == q; });
    if (it != profile.fields.end())
      it->name = field;
    else
      profile.fields.push_back({field, q});
  }
  for (std::size_t i = 0; i < profile.fields.size(); ++i)
    for (std::size_t j = i + 1; j < profile.fields.size(); ++j)
      if (profile.fields[i].name == profile.fields[j].name)
        throw UsageError("field name '" + profile.fields[i].name + "' is given to two quantities (" +
                         std::string(quantity_name(profile.fields[i].quantity)) + ", " +
                         std::string(quantity_name(profile.fields[j].quantity)) + ")");
  return profile;
}

void encode_points(const FieldProfile& profile, std::span<const RadarPoint> points, std::span<std::uint8_t> out) {
  const std::size_t nf = profile.fields.size();
  if (out.size() != points.size() * nf * sizeof(float))
    throw std::invalid_argument("encode_points: output holds " + std::to_string(out.size()) + " bytes, needs " +
                                std::to_string(points.size() * nf * sizeof(float)));
  // The raydar profile is RadarPoint's own memory layout: one copy.
  static_assert(sizeof(RadarPoint) == 9 * sizeof(float));
  bool native = nf == 9;
  for (std::size_t i = 0; native && i < nf; ++i) native = profile.fields[i].quantity == static_cast<PointQuantity>(i);
  if (native) {
    if (!points.empty()) std::memcpy(out.data(), points.data(), out.size());
    return;
  }
  std::uint8_t* dst = out.data();
  for (const RadarPoint& p : points)
    for (const ProfileField& f : profile.fields) {
      const float v = quantity_of(p, f.quantity);
      std::memcpy(dst, &v, sizeof v);
      dst += sizeof v;
    }
}

CloudDecoder::CloudDecoder(const FieldProfile& profile, const CloudLayout& layout, std::string where)
    : fields_(layout.fields), point_step_(layout.point_step), where_(std::move(where)) {
  if (layout.is_bigendian) throw DataError(where_ + ": big-endian PointCloud2 is not supported");
  std::vector<std::string> present;
  for (const auto& f : layout.fields) present.push_back(f.name);
  for (const ProfileField& pf : profile.fields) {
    auto it = std::find_if(layout.fields.begin(), layout.fields.end(),
                           [&](const FieldDesc& d) { return d.name == pf.name; });
    if (it == layout.fields.end())
      throw DataError(where_ + ": PointCloud2 has no field '" + pf.name + "' (" +
                      std::string(quantity_name(pf.quantity)) + " in profile '" + profile.name +
                      "'); fields present: " + join(present));
    if (it->datatype < 1 || it->datatype > 8)
      throw DataError(where_ + ": field '" + pf.name + "' has unknown PointField datatype " +
                      std::to_string(it->datatype));
    const FieldType t = static_cast<FieldType>(it->datatype);
    if (it->offset + type_size(t) > layout.point_step)
      throw DataError(where_ + ": field '" + pf.name + "' at offset " + std::to_string(it->offset) +
                      " lies outside point_step " + std::to_string(layout.point_step));
    bind_[static_cast<std::size_t>(pf.quantity)] = {it->offset, t, true};
  }
  for (PointQuantity q : {PointQuantity::x, PointQuantity::y, PointQuantity::z, PointQuantity::doppler})
    if (!bind_[static_cast<std::size_t>(q)].present)
      throw DataError(where_ + ": profile '" + profile.name + "' names no field for required quantity '" +
                      std::string(quantity_name(q)) + "'");
}

bool CloudDecoder::matches(const CloudLayout& layout) const {
  if (layout.point_step != point_step_ || layout.fields.size() != fields_.size() || layout.is_bigendian) return false;
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (layout.fields[i].name != fields_[i].name || layout.fields[i].offset != fields_[i].offset ||
        layout.fields[i].datatype != fields_[i].datatype)
      return false;
  return true;
}

void CloudDecoder::decode(const CloudLayout& layout, std::span<const std::uint8_t> data,
                          std::vector<RadarPoint>& points) const {
  const std::size_t width = layout.width, height = layout.height;
  if (static_cast<std::size_t>(point_step_) * width > layout.row_step ||
      static_cast<std::size_t>(layout.row_step) * height > data.size())
    throw DataError(where_ + ": PointCloud2 data holds " + std::to_string(data.size()) + " bytes, fewer than " +
                    std::to_string(width) + " x " + std::to_string(height) + " points of " +
                    std::to_string(point_step_) + " bytes (row_step " + std::to_string(layout.row_step) + ")");
  points.resize(width * height);
  auto at = [&](PointQuantity q) -> const Binding& { return bind_[static_cast<std::size_t>(q)]; };
  const Binding &bx = at(PointQuantity::x), &by = at(PointQuantity::y), &bz = at(PointQuantity::z);
  const Binding &bd = at(PointQuantity::doppler), &bs = at(PointQuantity::snr_db), &bp = at(PointQuantity::power);
  const Binding &br = at(PointQuantity::range), &ba = at(PointQuantity::azimuth), &be = at(PointQuantity::elevation);
  const Binding& bn = at(PointQuantity::noise_db);
  std::size_t k = 0;
  for (std::size_t row = 0; row < height; ++row) {
    const std::uint8_t* base = data.data() + row * layout.row_step;
    for (std::size_t col = 0; col < width; ++col, ++k) {
      const std::uint8_t* s = base + col * point_step_;
      RadarPoint& p = points[k];
      p.x = load_as_float(s + bx.offset, bx.type);
      p.y = load_as_float(s + by.offset, by.type);
      p.z = load_as_float(s + bz.offset, bz.type);
      p.doppler = load_as_float(s + bd.offset, bd.type);
      const float noise = bn.present ? load_as_float(s + bn.offset, bn.type) : 0.0f;
      const float snr = bs.present ? load_as_float(s + bs.offset, bs.type) : 0.0f;
      const float power = bp.present ? load_as_float(s + bp.offset, bp.type) : 0.0f;
      p.power = bp.present ? power : (bs.present && bn.present ? noise + snr : snr);
      p.snr_db = bs.present ? snr : (bp.present && bn.present ? power - noise : power);
      const double x = p.x, y = p.y, z = p.z;
      p.range = br.present ? load_as_float(s + br.offset, br.type) : static_cast<float>(std::sqrt(x * x + y * y + z * z));
      p.azimuth = ba.present ? load_as_float(s + ba.offset, ba.type) : static_cast<float>(std::atan2(y, x));
      p.elevation = be.present ? load_as_float(s + be.offset, be.type)
                               : static_cast<float>(std::atan2(z, std::hypot(x, y)));
    }
  }
}

}  // namespace raydar
