#include "recording/bag_reader.hpp"


#include <algorithm>
#include <charconv>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "recording/dataset_time.hpp"
#include "recording/ros_messages.hpp"
#include "recording/rosbag_include.hpp"
#include "recording/field_profiles.hpp"
#include "sim/error.hpp"
#include "sim/input_file.hpp"
#include "sim/tum.hpp"

namespace raydar {

bool is_ros1_bag(const std::filesystem::path& path) {
  if (!input_file_problem(path).empty()) return false;  // never open a FIFO or a device
  std::ifstream in(path, std::ios::binary);
  char magic[13] = {};
  return in.read(magic, sizeof magic) && std::memcmp(magic, "#ROSBAG V2.0\n", sizeof magic) == 0;
}

#if RAYDAR_HAVE_ROSBAG

namespace {

std::string strip_slash(std::string frame) {
  while (!frame.empty() && frame.front() == '/') frame.erase(0, 1);
  return frame;
}

// A tf transform, or "" in `problem` saying why it is not one (a zero or non-unit rotation, NaN).
Iso3 to_iso(const rosmsg::Transform& t, std::string& problem) {
  const StampedPose p{0.0, Vec3(t.translation.x, t.translation.y, t.translation.z),
                      Quat(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)};
  problem = pose_problem(p, nullptr);
  return problem.empty() ? make_iso(p.q_W_B, p.p_W) : Iso3::Identity();
}

// Deserialises a message into `msg` through `buffer`, so that msg's vectors keep their capacity
// (instantiate<T>() would allocate a fresh message per scan).
template <class M>
void deserialize_into(const rosbag::MessageInstance& m, std::vector<std::uint8_t>& buffer, M& msg) {
  buffer.resize(m.size());
  ros::serialization::OStream out(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  m.write(out);
  ros::serialization::IStream in(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ros::serialization::deserialize(in, msg);
}

// One topic's messages in record-time order.
struct TopicStream {
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool at_end() const { return it == view->end(); }
};

// ROS bag 2.0's top-level records (wiki.ros.org/Bags/Format/2.0): <u32 header_len><header>
// <u32 data_len><data>, a header being <u32 len>"name=value" fields. rosbag allocates every length it
// reads before checking it against the file (a 33 KB bag claiming a 1.1 GB header took 1.1 GB), so the
// structure rosbag::Bag::open walks is checked first: every record fits in the file, the bag
// header's index_pos and every chunk info's chunk_pos are record boundaries (of a chunk), and a
// chunk's uncompressed size is its data size when uncompressed and at most kMaxChunkRatio times it
// (or kMaxChunkBytes) when compressed, and every index entry after an uncompressed chunk is a message
// record of it (index_problem). "" when it holds, else what is wrong, naming the byte.
constexpr std::uint64_t kMaxChunkRatio = 1000, kMaxChunkBytes = 64u << 20;

struct BagRecord {
  std::uint64_t pos = 0;
  std::map<std::string, std::string> fields;
  std::uint32_t data_len = 0;
};

template <class T>
T field_value(const BagRecord& r, const char* name, T fallback) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end() || it->second.size() != sizeof(T)) return fallback;
  T v;
  std::memcpy(&v, it->second.data(), sizeof v);
  return v;
}

std::string record_at(std::uint64_t pos) { return "record at byte " + std::to_string(pos); }

// Reads the record at `pos` into `r`, checking that it ends by `end` (`end_name`: "the file" or
// "its chunk") and that its header is a whole sequence of fields: ros::Header::parse trusts a
// field's length up to 1 MB and copies past its buffer otherwise (found by libFuzzer under ASan: a
// message data header inside a chunk claiming 28 KB more than the chunk held). "" when it holds.
std::string read_record(std::ifstream& in, std::uint64_t pos, std::uint64_t end, const std::string& end_name,
                        BagRecord& r) {
  const std::string ends = " runs past the end of " + end_name + " (byte " + std::to_string(end) + ")";
  r.pos = pos;
  std::uint32_t header_len = 0;
  if (end - pos < 4 || !in.seekg(static_cast<std::streamoff>(pos)).read(reinterpret_cast<char*>(&header_len), 4))
    return record_at(pos) + ": " + end_name + " ends inside the record's header length";
  if (header_len > end - pos - 4) return record_at(pos) + ": header of " + std::to_string(header_len) + " bytes" + ends;
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  std::size_t k = 0;
  while (k + 4 <= header.size()) {
    std::uint32_t len = 0;
    std::memcpy(&len, header.data() + k, 4);
    if (len > header.size() - k - 4) return record_at(pos) + ": header field runs past the header";
    const std::string f = header.substr(k + 4, len);
    const std::size_t eq = f.find('=');
    if (eq != std::string::npos) r.fields[f.substr(0, eq)] = f.substr(eq + 1);
    k += 4 + len;
  }
  if (k != header.size()) return record_at(pos) + ": header ends inside a field's length";
  const std::uint64_t data_at = pos + 4 + header_len;
  if (end - data_at < 4 || !in.read(reinterpret_cast<char*>(&r.data_len), 4))
    return record_at(pos) + ": " + end_name + " ends inside the record's data length";
  if (r.data_len > end - data_at - 4) return record_at(pos) + ": data of " + std::to_string(r.data_len) + " bytes" + ends;
  return "";
}

// The records of the chunk read last, by their offset in its uncompressed data, with their op.
struct ChunkRecords {
  bool any = false, packed = false;
  std::map<std::uint64_t, std::string> op_at;
};

// An index data record (op 0x04, version 1: `count` entries of <u32 sec><u32 nsec><u32 offset>)
// lists where its connection's messages start in the chunk it follows; rosbag reads a message at
// that offset of the chunk's buffer without checking it (found by libFuzzer under ASan: an offset
// past the chunk's end read outside the buffer). Each offset must be a message data record of that
// chunk (op 0x02: what rosbag's writer indexes). Compressed chunks are left to rosbag. "" when it holds.
std::string index_problem(std::ifstream& in, const BagRecord& r, std::uint64_t data_at, const ChunkRecords& chunk) {
  if (field_value<std::uint32_t>(r, "ver", 0) != 1) return "";  // rosbag refuses other versions itself
  const std::uint32_t count = field_value<std::uint32_t>(r, "count", 0);
  if (std::uint64_t{count} * 12 > r.data_len)
    return record_at(r.pos) + ": index claims " + std::to_string(count) + " entries in " + std::to_string(r.data_len) + " bytes";
  if (!chunk.any || chunk.packed) return "";
  std::string data(std::size_t{count} * 12, '\0');
  if (!in.seekg(static_cast<std::streamoff>(data_at)).read(data.data(), static_cast<std::streamsize>(data.size())))
    return record_at(r.pos) + ": the file ends inside the index";
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint32_t offset = 0;
    std::memcpy(&offset, data.data() + 12 * std::size_t{i} + 8, 4);
    const auto at = chunk.op_at.find(offset);
    if (at == chunk.op_at.end() || at->second != "\x02")
      return record_at(r.pos) + ": index entry " + std::to_string(i) + " points at byte " + std::to_string(offset) +
             " of its chunk, which is not the start of a message record there";
  }
  return "";
}

std::string bag_layout_problem(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) return "cannot be read";
  std::vector<BagRecord> records;
  std::set<std::uint64_t> chunks;  // positions of chunk records
  ChunkRecords chunk;               // the last chunk's records (an index follows its chunk)
  for (std::uint64_t pos = 13; pos < size;) {
    BagRecord r;
    if (std::string problem = read_record(in, pos, size, "the file", r); !problem.empty()) return problem;
    const std::uint64_t data_at = static_cast<std::uint64_t>(in.tellg());  // just past data_len
    const auto op = r.fields.find("op");
    if (op != r.fields.end() && op->second == "\x05") {
      chunks.insert(pos);
      const auto compression = r.fields.find("compression");
      const std::uint32_t unpacked = field_value<std::uint32_t>(r, "size", 0);
      const bool packed = compression != r.fields.end() && compression->second != "none";
      const std::uint64_t most = packed ? std::max<std::uint64_t>(kMaxChunkRatio * r.data_len, kMaxChunkBytes) : r.data_len;
      if (unpacked > most || (!packed && unpacked != r.data_len))
        return record_at(pos) + ": chunk claims " + std::to_string(unpacked) + " uncompressed bytes for " +
               std::to_string(r.data_len) + " stored";
      // The records inside an uncompressed chunk (connections, message data) are what rosbag parses
      // when it reads a message; a compressed chunk's are checked by rosbag's decompressor only.
      const std::uint64_t chunk_end = data_at + r.data_len;
      chunk = ChunkRecords{true, packed, {}};
      for (std::uint64_t q = data_at; !packed && q < chunk_end;) {
        BagRecord inner;
        if (std::string problem = read_record(in, q, chunk_end, "its chunk", inner); !problem.empty()) return problem;
        const auto inner_op = inner.fields.find("op");
        chunk.op_at[q - data_at] = inner_op == inner.fields.end() ? std::string() : inner_op->second;
        q = static_cast<std::uint64_t>(in.tellg()) + inner.data_len;
      }
    } else if (op != r.fields.end() && op->second == "\x04") {
      if (std::string problem = index_problem(in, r, data_at, chunk); !problem.empty()) return problem;
    }
    pos = data_at + r.data_len;
    records.push_back(std::move(r));
  }
  if (records.empty()) return "has no bag header record";
  const std::uint64_t index_pos = field_value<std::uint64_t>(records.front(), "index_pos", 0);
  const bool boundary = index_pos == 0 || std::any_of(records.begin(), records.end(),
                                                      [&](const BagRecord& r) { return r.pos == index_pos; });
  if (!boundary) return "bag header's index_pos " + std::to_string(index_pos) + " is not the start of a record";
  for (const BagRecord& r : records) {
    const auto op = r.fields.find("op");
    if (op == r.fields.end() || op->second != "\x06") continue;
    const std::uint64_t chunk_pos = field_value<std::uint64_t>(r, "chunk_pos", 0);
    if (!chunks.count(chunk_pos))
      return record_at(r.pos) + ": chunk info's chunk_pos " + std::to_string(chunk_pos) + " is not the start of a chunk";
  }
  return "";
}

class BagSource final : public MergedSource {
 public:
  BagSource(std::filesystem::path path, const SourceOptions& options) : path_(std::move(path)), options_(options) {
    profile_ = with_field_names(field_profile(options.profile), options.field_names);
    if (const std::string problem = bag_layout_problem(path_); !problem.empty())
      throw DataError(name() + ": not a readable ROS1 bag: " + problem);
    try {
      bag_.open(path_.string(), rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw DataError(name() + ": cannot open ROS1 bag: " + e.what());
    }
    reading("its connections and transforms", [&] { setup(); });
  }

  const Calibration& calibration() const override { return calibration_; }
  std::string describe() const override { return "ROS1 bag " + path_.string(); }

  PoseTrajectory ground_truth() const override {
    PoseTrajectory poses;
    if (!topics_.count(options_.odom_topic)) return poses;
    reading(options_.odom_topic, [&] {
      rosbag::Bag bag(path_.string(), rosbag::bagmode::Read);
      rosbag::View view(bag, rosbag::TopicQuery(options_.odom_topic));
      for (const rosbag::MessageInstance& m : view) {
        auto o = m.instantiate<rosmsg::Odometry>();
        if (!o) throw DataError(name() + ": topic " + options_.odom_topic + " is " + m.getDataType() + ", not nav_msgs/Odometry");
        const auto& p = o->pose.pose;
        StampedPose pose{time_of(o->header.stamp), Vec3(p.position.x, p.position.y, p.position.z),
                         Quat(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z)};
        if (const std::string problem = pose_problem(pose, poses.empty() ? nullptr : &poses.back()); !problem.empty())
          throw DataError(name() + ": " + options_.odom_topic + " message " + std::to_string(poses.size() + 1) + ": " + problem);
        pose.q_W_B.normalize();
        poses.push_back(pose);
      }
    });
    return poses;
  }

 protected:
  bool read_imu(ImuSample& s) override {
    return reading(options_.imu_topic, [&] { return next_imu(s); });
  }

  bool read_scan(RadarScan& scan) override {
    return reading(options_.radar_topic, [&] { return next_scan(scan); });
  }

 private:
  // rosbag throws its own types for a corrupt chunk, index or data header, and the ROS
  // serialisation throws ros::Exception for a message shorter than its type. Every read of
  // messages goes through here, so that they reach the user as a DataError naming the bag and the
  // topic. (Found by libFuzzer: one flipped bit in an IMU message's data header ended the process
  // through std::terminate with rosbag::BagFormatException.)
  template <class F>
  auto reading(const std::string& topic, F&& read) const -> decltype(read()) {
    try {
      return read();
    } catch (const rosbag::BagException& e) {
      throw DataError(name() + ": reading " + topic + ": " + e.what());
    } catch (const ros::Exception& e) {
      throw DataError(name() + ": reading " + topic + ": " + e.what());
    }
  }

  bool next_imu(ImuSample& s) {
    if (!imu_.view || imu_.at_end()) return false;
    const rosbag::MessageInstance& m = *imu_.it;
    deserialize_into(m, buffer_, imu_msg_);
    s.stamp = time_of(imu_msg_.header.stamp);
    s.t_meas = s.stamp;
    s.arrival = time_of(m.getTime());
    const auto& g = imu_msg_.angular_velocity;
    const auto& a = imu_msg_.linear_acceleration;
    const auto& q = imu_msg_.orientation;
    s.gyro_rps = Vec3(g.x, g.y, g.z);
    s.accel_mps2 = Vec3(a.x, a.y, a.z);
    ++imu_count_;
    if (!s.gyro_rps.allFinite() || !s.accel_mps2.allFinite())
      throw DataError(name() + ": " + options_.imu_topic + " message " + std::to_string(imu_count_) +
                      ": angular_velocity or linear_acceleration is not a finite number");
    // sensor_msgs/Imu: orientation_covariance[0] = −1 means "no orientation"; a zero quaternion too.
    s.has_orientation = imu_msg_.orientation_covariance[0] != -1.0 && (q.x != 0 || q.y != 0 || q.z != 0 || q.w != 0);
    s.q_N_S = s.has_orientation ? Quat(q.w, q.x, q.y, q.z) : Quat::Identity();
    if (!s.q_N_S.coeffs().allFinite())
      throw DataError(name() + ": " + options_.imu_topic + " message " + std::to_string(imu_count_) + ": orientation is not a finite number");
    ++imu_.it;
    return true;
  }

  bool next_scan(RadarScan& scan) {
    if (radar_.at_end()) return false;
    const rosbag::MessageInstance& m = *radar_.it;
    deserialize_into(m, buffer_, cloud_msg_);
    layout_.fields.resize(cloud_msg_.fields.size());
    for (std::size_t i = 0; i < cloud_msg_.fields.size(); ++i) {
      layout_.fields[i].name.assign(cloud_msg_.fields[i].name.data(), cloud_msg_.fields[i].name.size());
      layout_.fields[i].offset = cloud_msg_.fields[i].offset;
      layout_.fields[i].datatype = cloud_msg_.fields[i].datatype;
    }
    layout_.point_step = cloud_msg_.point_step;
    layout_.row_step = cloud_msg_.row_step;
    layout_.width = cloud_msg_.width;
    layout_.height = cloud_msg_.height;
    layout_.is_bigendian = cloud_msg_.is_bigendian;
    if (!decoder_ || !decoder_->matches(layout_))
      decoder_ = std::make_unique<CloudDecoder>(profile_, layout_, name() + ": " + options_.radar_topic);
    decoder_->decode(layout_, std::span<const std::uint8_t>(cloud_msg_.data.data(), cloud_msg_.data.size()), scan.points);
    scan.truth.clear();
    scan.seq = cloud_msg_.header.seq;
    scan.stamp = time_of(cloud_msg_.header.stamp);
    scan.t_meas = scan.stamp;
    scan.arrival = time_of(m.getTime());
    ++radar_.it;
    return true;
  }

 private:
  std::string name() const { return path_.string(); }

  double time_of(const ros::Time& t) const {
    return from_ns((static_cast<std::int64_t>(t.sec) - origin_sec_) * 1'000'000'000 + static_cast<std::int64_t>(t.nsec));
  }

  std::string topic_list() const {
    std::string s;
    for (const auto& [topic, type] : topics_) s += (s.empty() ? "" : ", ") + topic + " (" + type + ")";
    return s.empty() ? "none" : s;
  }

  void require_topic(const std::string& topic, const std::string& type, const char* option) const {
    auto it = topics_.find(topic);
    if (it == topics_.end())
      throw DataError(name() + ": no topic " + topic + " (set " + option + "); topics in the bag: " + topic_list());
    if (it->second != type)
      throw DataError(name() + ": topic " + topic + " is " + it->second + ", expected " + type);
  }

  void setup() {
    rosbag::View all(bag_);
    const ConnectionHeaderOrigin found = scan_connections(all);
    require_topic(options_.radar_topic, "sensor_msgs/PointCloud2", "radar_topic");
    if (!options_.imu_topic.empty()) require_topic(options_.imu_topic, "sensor_msgs/Imu", "imu_topic");

    if (options_.time_origin_sec)
      origin_sec_ = *options_.time_origin_sec;
    else if (found.present)
      origin_sec_ = found.sec;
    else
      origin_sec_ = all.size() ? static_cast<std::int64_t>(all.getBeginTime().sec) : 0;

    radar_.view = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(options_.radar_topic));
    radar_.it = radar_.view->begin();
    if (!options_.imu_topic.empty()) {
      imu_.view = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(options_.imu_topic));
      imu_.it = imu_.view->begin();
    }
    calibration_ = calibration_from_tf(options_.calibration_file ? read_partial_calibration_yaml(*options_.calibration_file)
                                                                    : PartialCalibration{});
  }

  struct ConnectionHeaderOrigin {
    bool present = false;
    std::int64_t sec = 0;
  };
  ConnectionHeaderOrigin scan_connections(rosbag::View& all) {
    ConnectionHeaderOrigin origin;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      topics_[c->topic] = c->datatype;
      if (c->topic == options_.radar_topic && c->header) {
        auto it = c->header->find("raydar_time_origin_sec");
        if (it != c->header->end()) {
          origin.present = true;
          const std::string& v = it->second;
          const auto r = std::from_chars(v.data(), v.data() + v.size(), origin.sec);
          if (r.ec != std::errc() || r.ptr != v.data() + v.size())
            throw DataError(name() + ": " + c->topic + ": connection header raydar_time_origin_sec '" + v +
                            "' is not an integer number of seconds");
        }
      }
    }
    return origin;
  }

  // The first message's header.frame_id on `topic`.
  template <class M>
  std::string first_frame(const std::string& topic) {
    rosbag::View v(bag_, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : v) {
      M msg;
      deserialize_into(m, buffer_, msg);
      return strip_slash(rosmsg::str(msg.header.frame_id));
    }
    return {};
  }

  // Extrinsics the file does not give come from tf.
  Calibration calibration_from_tf(const PartialCalibration& given) {
    const std::string base = strip_slash(options_.base_frame);
    std::string radar;
    if (!given.T_B_radar)
      radar = options_.radar_frame.empty() ? first_frame<rosmsg::PointCloud2>(options_.radar_topic) : strip_slash(options_.radar_frame);
    std::string imu;
    if (!options_.imu_topic.empty() && !given.T_B_imu)
      imu = options_.imu_frame.empty() ? first_frame<rosmsg::Imu>(options_.imu_topic) : strip_slash(options_.imu_frame);

    // child → (parent, T_parent_child), first sample of each edge.
    std::map<std::string, std::pair<std::string, Iso3>> edges;
    auto chain = [&](const std::string& frame, std::string& root) {
      Iso3 T = Iso3::Identity();  // T_root_frame
      std::string f = frame;
      std::set<std::string> seen;
      for (auto it = edges.find(f); it != edges.end() && seen.insert(f).second; it = edges.find(f)) {
        T = it->second.second * T;
        f = it->second.first;
      }
      root = f;
      return T;
    };
    auto resolve = [&](const std::string& frame, Iso3& T_base_frame) {
      if (frame == base) {
        T_base_frame = Iso3::Identity();
        return true;
      }
      std::string root_f, root_b;
      const Iso3 T_root_frame = chain(frame, root_f), T_root_base = chain(base, root_b);
      if (root_f != root_b) return false;
      T_base_frame = T_root_base.inverse() * T_root_frame;
      return true;
    };
    std::vector<std::string> tf_topics;
    for (const auto& t : options_.tf_topics)
      if (topics_.count(t)) tf_topics.push_back(t);
    Calibration c;
    auto done = [&] { return (given.T_B_radar || resolve(radar, c.T_B_radar)) && (imu.empty() || resolve(imu, c.T_B_imu)); };
    if (!tf_topics.empty() && !done()) {
      rosbag::View v(bag_, rosbag::TopicQuery(tf_topics));
      for (const rosbag::MessageInstance& m : v) {
        auto tf = m.instantiate<rosmsg::TFMessage>();
        if (!tf) throw DataError(name() + ": topic " + m.getTopic() + " is " + m.getDataType() + ", not tf2_msgs/TFMessage");
        for (const auto& ts : tf->transforms) {
          std::string problem;
          const Iso3 T = to_iso(ts.transform, problem);
          if (!problem.empty())
            throw DataError(name() + ": " + m.getTopic() + ": transform " + rosmsg::str(ts.header.frame_id) + " → " +
                            rosmsg::str(ts.child_frame_id) + ": " + problem);
          edges.try_emplace(strip_slash(rosmsg::str(ts.child_frame_id)), strip_slash(rosmsg::str(ts.header.frame_id)), T);
        }
        if (done()) break;
      }
    }
    for (const auto& [frame, T, what] : {std::tuple{radar, &c.T_B_radar, "radar"}, std::tuple{imu, &c.T_B_imu, "IMU"}}) {
      if (what == std::string("IMU") ? (given.T_B_imu || imu.empty()) : given.T_B_radar.has_value()) continue;
      if (frame.empty())
        throw DataError(name() + ": the " + what + " messages have an empty header.frame_id; set SourceOptions::" +
                        (what == std::string("IMU") ? "imu_frame" : "radar_frame") + " or a calibration file");
      if (!resolve(frame, *T))
        throw DataError(name() + ": no transform " + base + " → " + frame + " (" + what + ") on " +
                        (tf_topics.empty() ? std::string("any tf topic (none in the bag)") : tf_topics.front() +
                                                 (tf_topics.size() > 1 ? " or " + tf_topics.back() : "")) +
                        "; pass a calibration file (calibration.yaml format)");
    }
    if (given.T_B_radar) c.T_B_radar = *given.T_B_radar;
    if (given.T_B_imu) c.T_B_imu = *given.T_B_imu;
    else if (imu.empty()) c.T_B_imu = Iso3::Identity();
    return c;
  }

  std::filesystem::path path_;
  SourceOptions options_;
  FieldProfile profile_;
  rosbag::Bag bag_;
  std::map<std::string, std::string> topics_;  // topic → datatype
  std::int64_t origin_sec_ = 0;
  std::size_t imu_count_ = 0;
  Calibration calibration_;
  TopicStream radar_, imu_;
  std::vector<std::uint8_t> buffer_;
  rosmsg::PointCloud2 cloud_msg_;
  rosmsg::Imu imu_msg_;
  CloudLayout layout_;
  std::unique_ptr<CloudDecoder> decoder_;
};

}  // namespace

std::unique_ptr<MeasurementSource> open_bag_source(const std::filesystem::path& path, const SourceOptions& options) {
  if (const std::string problem = input_file_problem(path); !problem.empty()) throw DataError(path.string() + ": " + problem);
  if (!is_ros1_bag(path)) throw DataError(path.string() + ": not a ROS1 bag (no '#ROSBAG V2.0' header)");
  return std::make_unique<BagSource>(path, options);
}

#else  // RAYDAR_HAVE_ROSBAG

std::unique_ptr<MeasurementSource> open_bag_source(const std::filesystem::path& path, const SourceOptions&) {
  throw DataError(path.string() + ": " + kNoRosbagSupport);
}

#endif  // RAYDAR_HAVE_ROSBAG

}  // namespace raydar
