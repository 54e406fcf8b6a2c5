#include "recording/ply_cloud.hpp"

#include <array>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "recording/dataset_time.hpp"
#include "sim/error.hpp"

namespace raydar {

static_assert(std::endian::native == std::endian::little, "PLY I/O assumes a little-endian host");

namespace {

constexpr std::array<const char*, 9> kPointProps = {"x",     "y",     "z",       "doppler",  "snr_db",
                                                    "power", "range", "azimuth", "elevation"};
// Truth side channel: name, PLY type, size.
struct TruthProp {
  const char* name;
  const char* type;
  std::size_t size;
};
constexpr std::array<TruthProp, 8> kTruthProps = {{{"truth_range", "float", 4},
                                                   {"truth_doppler", "float", 4},
                                                   {"truth_vx", "float", 4},
                                                   {"truth_vy", "float", 4},
                                                   {"truth_vz", "float", 4},
                                                   {"material", "ushort", 2},
                                                   {"object_id", "uint", 4},
                                                   {"flags", "uchar", 1}}};
constexpr std::size_t kTruthBytes = 5 * 4 + 2 + 4 + 1;

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

template <class T>
void put(std::uint8_t*& dst, T v) {
  std::memcpy(dst, &v, sizeof v);
  dst += sizeof v;
}

// PLY scalar types → (size, tag). tag: 'i' signed, 'u' unsigned, 'f' float.
bool scalar_type(const std::string& t, std::size_t& size, char& tag) {
  static const struct {
    const char* a;
    const char* b;
    std::size_t size;
    char tag;
  } types[] = {{"char", "int8", 1, 'i'},   {"uchar", "uint8", 1, 'u'},   {"short", "int16", 2, 'i'},
               {"ushort", "uint16", 2, 'u'}, {"int", "int32", 4, 'i'},     {"uint", "uint32", 4, 'u'},
               {"float", "float32", 4, 'f'}, {"double", "float64", 8, 'f'}};
  for (const auto& e : types)
    if (t == e.a || t == e.b) {
      size = e.size;
      tag = e.tag;
      return true;
    }
  return false;
}

struct Prop {
  std::string name;
  std::size_t offset = 0, size = 0;
  char tag = 'f';
};

double load(const std::uint8_t* p, const Prop& q) {
  switch (q.tag) {
    case 'f':
      if (q.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'i': {
      std::int64_t v = 0;
      std::memcpy(&v, p, q.size);
      const int shift = 64 - 8 * static_cast<int>(q.size);
      return static_cast<double>((v << shift) >> shift);  // sign-extend
    }
    default: {
      std::uint64_t v = 0;
      std::memcpy(&v, p, q.size);
      return static_cast<double>(v);
    }
  }
}

float load_float(const std::uint8_t* p, const Prop& q) {
  if (q.tag == 'f' && q.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  return static_cast<float>(load(p, q));
}

}  // namespace

void write_radar_ply(const std::filesystem::path& path, const RadarScan& scan) {
  const bool with_truth = !scan.truth.empty();
  if (with_truth && scan.truth.size() != scan.points.size())
    throw DataError(path.string() + ": scan " + std::to_string(scan.seq) + " has " + std::to_string(scan.points.size()) +
                    " points but " + std::to_string(scan.truth.size()) + " truth entries");
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\n"
    << "comment raydar radar scan; points in the radar frame (x boresight, y left, z up); doppler m/s, positive receding\n"
    << "comment seq " << scan.seq << "\n"
    << "comment t_meas " << format_ns(to_ns(scan.t_meas)) << "\n"
    << "comment stamp " << format_ns(to_ns(scan.stamp)) << "\n"
    << "comment arrival " << format_ns(to_ns(scan.arrival)) << "\n"
    << "element vertex " << scan.points.size() << "\n";
  for (const char* p : kPointProps) h << "property float " << p << "\n";
  if (with_truth)
    for (const auto& p : kTruthProps) h << "property " << p.type << " " << p.name << "\n";
  h << "end_header\n";
  const std::string header = h.str();

  const std::size_t stride = sizeof(RadarPoint) + (with_truth ? kTruthBytes : 0);
  std::vector<std::uint8_t> body(stride * scan.points.size());
  if (!with_truth) {
    if (!body.empty()) std::memcpy(body.data(), scan.points.data(), body.size());
  } else {
    std::uint8_t* dst = body.data();
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      std::memcpy(dst, &scan.points[i], sizeof(RadarPoint));
      dst += sizeof(RadarPoint);
      const RadarPointTruth& t = scan.truth[i];
      put(dst, t.range);
      put(dst, t.doppler);
      put(dst, t.vx);
      put(dst, t.vy);
      put(dst, t.vz);
      put(dst, t.material);
      put(dst, t.object_id);
      put(dst, t.flags);
    }
  }
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw DataError(path.string() + ": cannot open for writing: " + std::strerror(errno));
  if (std::fwrite(header.data(), 1, header.size(), f.get()) != header.size() ||
      (!body.empty() && std::fwrite(body.data(), 1, body.size(), f.get()) != body.size()) || std::fflush(f.get()) != 0)
    throw DataError(path.string() + ": write failed: " + std::strerror(errno));
}

void read_radar_ply(const std::filesystem::path& path, RadarScan& scan, bool read_truth) {
  const std::string name = path.string();
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw DataError(name + ": cannot open radar scan: " + std::strerror(errno));
  auto fail = [&](int line, const std::string& what) -> void {
    throw DataError(name + ":" + std::to_string(line) + ": " + what);
  };

  // Header: text lines up to end_header.
  std::vector<Prop> props;
  std::size_t vertices = 0, stride = 0;
  bool have_format = false, have_vertex = false;
  char buf[512];
  int line = 0;
  for (;;) {
    if (!std::fgets(buf, sizeof buf, f.get())) fail(line + 1, "PLY header ends before end_header");
    ++line;
    std::string l(buf);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r')) l.pop_back();
    std::istringstream in(l);
    std::string word;
    in >> word;
    if (line == 1) {
      if (l != "ply") fail(1, "not a PLY file (first line is not 'ply')");
      continue;
    }
    if (word == "end_header") break;
    if (word == "format") {
      std::string fmt;
      in >> fmt;
      if (fmt != "binary_little_endian") fail(line, "PLY format '" + fmt + "' is not supported (binary_little_endian only)");
      have_format = true;
    } else if (word == "comment") {
      std::string key, value;
      in >> key >> value;
      std::int64_t ns = 0;
      if (key == "seq") {
        scan.seq = static_cast<std::uint32_t>(std::strtoul(value.c_str(), nullptr, 10));
      } else if ((key == "t_meas" || key == "stamp" || key == "arrival") && parse_ns(value, ns)) {
        (key == "t_meas" ? scan.t_meas : key == "stamp" ? scan.stamp : scan.arrival) = from_ns(ns);
      }
    } else if (word == "element") {
      std::string el;
      in >> el;
      if (el != "vertex") fail(line, "element '" + el + "' is not supported (a radar scan has only vertices)");
      if (!(in >> vertices)) fail(line, "element vertex has no count");
      have_vertex = true;
    } else if (word == "property") {
      if (!have_vertex) fail(line, "property before element vertex");
      std::string type, pname;
      in >> type >> pname;
      Prop p;
      if (type == "list") fail(line, "list property is not supported in a radar scan");
      if (!scalar_type(type, p.size, p.tag)) fail(line, "unknown PLY property type '" + type + "'");
      p.name = pname;
      p.offset = stride;
      stride += p.size;
      props.push_back(p);
    } else if (!word.empty() && word != "obj_info") {
      fail(line, "unexpected PLY header line '" + l + "'");
    }
  }
  if (!have_format) fail(line, "PLY header has no format line");
  if (!have_vertex) fail(line, "PLY header has no element vertex");

  auto find = [&](const char* pname) -> const Prop* {
    for (const auto& p : props)
      if (p.name == pname) return &p;
    return nullptr;
  };
  std::array<const Prop*, 9> pp{};
  for (std::size_t i = 0; i < kPointProps.size(); ++i) {
    pp[i] = find(kPointProps[i]);
    if (!pp[i]) fail(line, std::string("PLY vertex has no property '") + kPointProps[i] + "'");
  }
  std::array<const Prop*, 8> tp{};
  bool has_truth = true;
  for (std::size_t i = 0; i < kTruthProps.size(); ++i) has_truth = (tp[i] = find(kTruthProps[i].name)) && has_truth;

  std::vector<std::uint8_t> body(stride * vertices);
  if (!body.empty() && std::fread(body.data(), 1, body.size(), f.get()) != body.size())
    throw DataError(name + ": PLY body is shorter than " + std::to_string(vertices) + " vertices of " +
                    std::to_string(stride) + " bytes");

  scan.points.resize(vertices);
  bool native = stride == sizeof(RadarPoint);
  for (std::size_t i = 0; native && i < pp.size(); ++i) native = pp[i]->offset == 4 * i && pp[i]->tag == 'f' && pp[i]->size == 4;
  if (native) {
    if (!body.empty()) std::memcpy(scan.points.data(), body.data(), body.size());
  } else {
    for (std::size_t k = 0; k < vertices; ++k) {
      const std::uint8_t* s = body.data() + k * stride;
      float v[9];
      for (std::size_t i = 0; i < 9; ++i) v[i] = load_float(s + pp[i]->offset, *pp[i]);
      std::memcpy(&scan.points[k], v, sizeof v);
    }
  }
  scan.truth.clear();
  if (read_truth && has_truth) {
    scan.truth.resize(vertices);
    for (std::size_t k = 0; k < vertices; ++k) {
      const std::uint8_t* s = body.data() + k * stride;
      RadarPointTruth& t = scan.truth[k];
      t.range = load_float(s + tp[0]->offset, *tp[0]);
      t.doppler = load_float(s + tp[1]->offset, *tp[1]);
      t.vx = load_float(s + tp[2]->offset, *tp[2]);
      t.vy = load_float(s + tp[3]->offset, *tp[3]);
      t.vz = load_float(s + tp[4]->offset, *tp[4]);
      t.material = static_cast<std::uint16_t>(load(s + tp[5]->offset, *tp[5]));
      t.object_id = static_cast<std::uint32_t>(load(s + tp[6]->offset, *tp[6]));
      t.flags = static_cast<std::uint8_t>(load(s + tp[7]->offset, *tp[7]));
    }
  }
}

}  // namespace raydar
