// Bad input to the dataset readers: a DataError (or UsageError for bad options) that names the
// file, line, topic, field or frame.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "tests/support/recording_streams.hpp"
#include "recording/field_profiles.hpp"
#include "recording/ply_cloud.hpp"
#include "sim/ply.hpp"
#include "sim/error.hpp"

namespace raydar {
namespace {

class DatasetErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(testing::fresh_dir("errors"));
    const auto s = testing::make_synthetic(0.3);
    DatasetWriter w(*dir_, DatasetOptions{}, s.calibration);
    testing::write_synthetic(w, s);
    w.finish();
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    std::filesystem::remove_all(testing::fresh_dir("errors_edited_bags"));
    delete dir_;
  }
  // A copy of the dataset folder to damage.
  static std::filesystem::path copy(const std::string& name) {
    const auto to = testing::fresh_dir("errors_" + name);
    std::filesystem::copy(*dir_, to, std::filesystem::copy_options::recursive);
    return to;
  }
  static void replace_line(const std::filesystem::path& file, int line_no, const std::string& text) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    lines.at(line_no - 1) = text;
    std::ofstream out(file);
    for (const auto& l : lines) out << l << "\n";
  }
  static std::filesystem::path* dir_;
};
std::filesystem::path* DatasetErrors::dir_ = nullptr;

// The whole file, to damage a copy of a bag byte by byte.
std::string bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Opens and drains `path`; returns the DataError's message ("" if none was thrown).
std::string data_error(const std::filesystem::path& path, const SourceOptions& options = {}) {
  try {
    auto src = MeasurementSource::open(path, options);
    MeasurementEvent ev;
    while (src->next(ev)) {
    }
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_MENTIONS(message, part) \
  EXPECT_NE((message).find(part), std::string::npos) << "message: '" << (message) << "' lacks '" << (part) << "'"

TEST_F(DatasetErrors, MissingPathNamesThePath) {
  const std::string e = data_error("/nonexistent/raydar/run");
  EXPECT_MENTIONS(e, "/nonexistent/raydar/run");
  EXPECT_MENTIONS(e, "no such dataset folder or bag");
}

TEST_F(DatasetErrors, FileThatIsNotABagSaysSo) {
  const auto f = *dir_ / "truth.tum";
  const std::string e = data_error(f);
  EXPECT_MENTIONS(e, f.string());
  EXPECT_MENTIONS(e, "not a ROS1 bag");
}

TEST_F(DatasetErrors, TruncatedBagIsADataError) {
  const auto d = copy("truncated");
  std::filesystem::resize_file(d / "dataset.bag", 600);
  const std::string e = data_error(d / "dataset.bag");
  EXPECT_MENTIONS(e, "dataset.bag");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, FolderWithoutImuCsvNamesTheFile) {
  const auto d = copy("noimu");
  std::filesystem::remove(d / "imu.csv");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "imu.csv").string());
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, EmptyFolderNamesTheCalibrationFile) {
  const auto d = testing::fresh_dir("errors_empty");
  std::filesystem::create_directories(d);
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "calibration.yaml").string());
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, MalformedImuRowNamesFileLineAndColumn) {
  const auto d = copy("badimu");
  replace_line(d / "imu.csv", 4, "0.0075,0.0076,0.01,abc,0,0,0,0,9.8,nan,nan,nan,nan");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "imu.csv").string() + ":4: column 4: 'abc' is not a number");
  replace_line(d / "imu.csv", 4, "0.0075,0.0076");
  EXPECT_MENTIONS(data_error(d), "imu.csv:4: expected 13 columns, got 2");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, PointCountMismatchNamesThePly) {
  const auto d = copy("badcount");
  replace_line(d / "radar" / "scans.csv", 2, "100,0.010000000,-0.005000000,0.110000000,999");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, "000100.ply");
  EXPECT_MENTIONS(e, "999");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, TruncatedPlyNamesThePly) {
  const auto d = copy("badply");
  const auto ply = d / "radar" / "000101.ply";
  std::filesystem::resize_file(ply, std::filesystem::file_size(ply) - 10);
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, "000101.ply");
  EXPECT_MENTIONS(e, "but only");
  std::filesystem::remove_all(d);
}

// Issue #18 item 10: a 367 KB scan claiming 5e7 vertices took 3.1 GB and 18 s before failing; its
// count is bounded by the file's size before anything is allocated, and the error names the line.
TEST_F(DatasetErrors, PlyClaimingMoreVerticesThanItsSizeNamesTheHeaderLine) {
  const auto d = copy("plyclaims");
  const auto ply = d / "radar" / "000101.ply";
  std::string bytes = bytes_of(ply);
  const std::size_t at = bytes.find("element vertex ");
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  bytes.replace(at, bytes.find('\n', at) - at, "element vertex 50000000");
  bytes.resize(367 * 1024, '\0');
  std::ofstream(ply, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, ply.string() + ":" + std::to_string(line) + ": element vertex claims 50000000 records");
  std::filesystem::remove_all(d);
}

// A FIFO in place of a scan PLY blocked the reader forever; it is refused by type.
TEST_F(DatasetErrors, FifoInPlaceOfAPlyIsRefused) {
  const auto d = copy("plyfifo");
  const auto ply = d / "radar" / "000101.ply";
  std::filesystem::remove(ply);
  ASSERT_EQ(::mkfifo(ply.c_str(), 0600), 0);
  EXPECT_MENTIONS(data_error(d), ply.string() + ": is a FIFO, not a regular file");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, CalibrationWithoutImuExtrinsicNamesTheKey) {
  const auto d = copy("badcal");
  std::ofstream(d / "calibration.yaml") << "T_B_radar: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\n";
  EXPECT_MENTIONS(data_error(d), "missing key 'T_B_imu'");
  std::ofstream(d / "calibration.yaml") << "T_B_radar: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 2]}\nT_B_imu: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\n";
  EXPECT_MENTIONS(data_error(d), "calibration.yaml:1: T_B_radar: quaternion norm");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, MissingTopicNamesTheTopicAndListsThePresentOnes) {
  SourceOptions o;
  o.radar_topic = "/hugin_raf_1/radar_data";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "no topic /hugin_raf_1/radar_data");
  EXPECT_MENTIONS(e, "/radar/points (sensor_msgs/PointCloud2)");
}

TEST_F(DatasetErrors, TopicOfTheWrongTypeNamesBothTypes) {
  SourceOptions o;
  o.radar_topic = "/imu/data";
  EXPECT_MENTIONS(data_error(*dir_ / "dataset.bag", o), "topic /imu/data is sensor_msgs/Imu, expected sensor_msgs/PointCloud2");
}

TEST_F(DatasetErrors, MissingFieldNamesTheFieldTheProfileAndTheFieldsPresent) {
  SourceOptions o;
  o.profile = "reve";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "/radar/points: PointCloud2 has no field 'v_doppler_mps'");
  EXPECT_MENTIONS(e, "profile 'reve'");
  EXPECT_MENTIONS(e, "fields present: x, y, z, doppler");
}

TEST_F(DatasetErrors, MissingTransformNamesTheFrames) {
  SourceOptions o;
  o.radar_frame = "hugin_raf_1";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "no transform base_link → hugin_raf_1 (radar)");
  EXPECT_MENTIONS(e, "calibration file");
}

TEST_F(DatasetErrors, UnknownProfileIsAUsageErrorListingTheProfiles) {
  SourceOptions o;
  o.profile = "arbe";
  try {
    MeasurementSource::open(*dir_ / "dataset.bag", o);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_MENTIONS(std::string(e.what()), "allowed: raydar, reve, hugin, 4dradarslam");
  }
  o.profile = "raydar";
  o.field_names = {{"velocity", "rdot"}};
  EXPECT_THROW(MeasurementSource::open(*dir_ / "dataset.bag", o), UsageError);
}

// Found by libFuzzer (tests/fuzz/corpus/bag/header_claims_1g.bag): rosbag allocates every record
// length it reads, so a connection record claiming a 1.1 GB header in a small bag took 1.1 GB. The
// bag's record structure is bounded by the file's size before rosbag opens it.
TEST_F(DatasetErrors, BagRecordsClaimingMoreThanTheFileAreRefusedBeforeRosbagAllocates) {
  const auto d = copy("bagclaims");
  const auto bag = d / "dataset.bag";
  std::string bytes = bytes_of(bag);
  const std::size_t field = bytes.find("index_pos=");
  ASSERT_NE(field, std::string::npos);
  std::uint64_t index_pos = 0;
  std::memcpy(&index_pos, bytes.data() + field + 10, 8);
  ASSERT_LT(index_pos + 4, bytes.size());
  auto write_with = [&](std::size_t at, const void* value, std::size_t n) {
    std::string edited = bytes;
    std::memcpy(edited.data() + at, value, n);
    std::ofstream(bag, std::ios::binary | std::ios::trunc) << edited;
  };
  const std::uint32_t huge = 1157627904;  // the finding's length
  write_with(index_pos, &huge, 4);
  EXPECT_MENTIONS(data_error(bag), bag.string() + ": not a readable ROS1 bag: record at byte " + std::to_string(index_pos) +
                                       ": header of 1157627904 bytes runs past the end of the file");
  const std::uint64_t off_by_one = index_pos + 1;
  write_with(field + 10, &off_by_one, 8);
  EXPECT_MENTIONS(data_error(bag), "index_pos " + std::to_string(off_by_one) + " is not the start of a record");
  std::filesystem::remove_all(d);
}

// Found by libFuzzer (tests/fuzz/corpus/bag/imu_data_header_bit_flip.bag, one flipped bit in an IMU
// message's data header): rosbag::BagFormatException escaped the stream and ended the process
// through std::terminate. That input is now refused by the layout check (next test); what remains
// is a message whose bytes are shorter than its type says — ROS's deserialiser throws
// ros::serialization::StreamOverrunException — which must also reach the user as a DataError naming
// the bag and the topic, as every rosbag exception does.
TEST_F(DatasetErrors, AMessageShorterThanItsTypeIsADataErrorNamingTheBagAndTopic) {
  const auto d = copy("overrun");
  const auto path = d / "dataset.bag";
  std::string bytes = bytes_of(path);
  const std::string frame("\x03\x00\x00\x00imu", 7);  // the last IMU message's header.frame_id
  const std::size_t at = bytes.rfind(frame);
  ASSERT_NE(at, std::string::npos);
  const std::uint32_t huge = 0x00ffffff;
  std::memcpy(bytes.data() + at, &huge, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = data_error(path);
  EXPECT_MENTIONS(e, path.string() + ": reading /imu/data: ");
  std::filesystem::remove_all(d);
}

// A bag of the fuzz corpus (tests/fuzz/corpus/bag/) refused before rosbag reads it, naming the
// record's byte and `why`.
void expect_refused_corpus_bag(const std::string& name, const std::string& why) {
  const std::filesystem::path bag = std::filesystem::path(RAYDAR_SOURCE_DIR "/tests/fuzz/corpus/bag") / name;
  const std::string e = data_error(bag);
  EXPECT_MENTIONS(e, bag.string() + ": not a readable ROS1 bag: record at byte ");
  EXPECT_MENTIONS(e, why);
}

// Found by libFuzzer under ASan (tests/fuzz/corpus/bag/chunk_message_header_overrun.bag): a field of
// a message data header inside a chunk claimed more bytes than the header held, and ROS's
// Header::parse (which trusts lengths up to 1 MB) copied past its buffer. The records inside every
// uncompressed chunk are bounded like the top-level ones before rosbag reads them.
TEST_F(DatasetErrors, ARecordInsideAChunkClaimingMoreThanItsHeaderIsRefusedBeforeRosbagParsesIt) {
  expect_refused_corpus_bag("chunk_message_header_overrun.bag", ": header field runs past the header");
  // The same for a record written by raydar: one field length inside the first chunk made too long.
  const auto d = copy("chunkfield");
  const auto path = d / "dataset.bag";
  std::string bytes = bytes_of(path);
  const std::size_t conn = bytes.find("conn=", bytes.find("op=\x05") + 1);  // a field inside the first chunk
  ASSERT_NE(conn, std::string::npos);
  std::uint32_t len = 0;
  std::memcpy(&len, bytes.data() + conn - 4, 4);
  len += 20000;
  std::memcpy(bytes.data() + conn - 4, &len, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_MENTIONS(data_error(path), ": header field runs past the header");
  std::filesystem::remove_all(d);
}

// The first top-level record of `bytes` (a ROS bag 2.0) whose op field is `op`: where its header's
// fields and its data start.
struct RecordAt {
  std::size_t header = 0, data = 0;  // byte of the header's first field; of the data
  std::uint32_t data_len = 0;
  std::map<std::string, std::size_t> value_at;  // field name → byte of its value
};
RecordAt first_record(const std::string& bytes, char op) {
  for (std::size_t pos = 13; pos + 4 <= bytes.size();) {
    RecordAt r;
    std::uint32_t header_len = 0;
    std::memcpy(&header_len, bytes.data() + pos, 4);
    r.header = pos + 4;
    for (std::size_t k = r.header; k + 4 <= r.header + header_len;) {
      std::uint32_t len = 0;
      std::memcpy(&len, bytes.data() + k, 4);
      const std::size_t eq = bytes.find('=', k + 4);
      r.value_at[bytes.substr(k + 4, eq - k - 4)] = eq + 1;
      k += 4 + len;
    }
    std::memcpy(&r.data_len, bytes.data() + r.header + header_len, 4);
    r.data = r.header + header_len + 4;
    if (r.value_at.count("op") && bytes[r.value_at["op"]] == op) return r;
    pos = r.data + r.data_len;
  }
  ADD_FAILURE() << "no record with op " << int(op);
  return {};
}

// Found by libFuzzer under ASan (a 5-minute run with a random seed): an index entry's offset past
// its chunk's end; rosbag read a message header there, outside the chunk's buffer.
TEST_F(DatasetErrors, AnIndexEntryThatIsNotAMessageOfItsChunkIsRefusedBeforeRosbagReadsThere) {
  expect_refused_corpus_bag("index_offset_outside_chunk.bag", "which is not the start of a message record there");
  // The same for a bag written by raydar: its first index entry moved one byte into its message,
  // then past the chunk; and the index claiming one entry more than its data holds.
  const auto d = copy("index_offset");
  const auto path = d / "dataset.bag";
  const std::string good = bytes_of(path);
  const RecordAt index = first_record(good, '\x04');
  ASSERT_TRUE(index.value_at.count("count"));
  std::uint32_t count = 0, first = 0;
  std::memcpy(&count, good.data() + index.value_at.at("count"), 4);
  ASSERT_GT(count, 0u);
  ASSERT_EQ(index.data_len, 12u * count);
  std::memcpy(&first, good.data() + index.data + 8, 4);  // <u32 sec><u32 nsec><u32 offset>
  for (const std::uint32_t bump : {1u, 1u << 30}) {
    std::string bytes = good;
    const std::uint32_t offset = first + bump;
    std::memcpy(bytes.data() + index.data + 8, &offset, 4);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    EXPECT_MENTIONS(data_error(path), ": index entry 0 points at byte " + std::to_string(offset) + " of its chunk");
  }
  std::string bytes = good;
  const std::uint32_t more = count + 1;
  std::memcpy(bytes.data() + index.value_at.at("count"), &more, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_MENTIONS(data_error(path), ": index claims " + std::to_string(more) + " entries in " + std::to_string(12 * count) + " bytes");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << good;
  EXPECT_EQ(data_error(path), "");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, CalibrationFileOverridesTheBagsTransforms) {
  const auto d = copy("calfile");
  std::ofstream(d / "other.yaml") << "T_B_radar: {xyz: [5, 6, 7], qxyzw: [0, 0, 0, 1]}\nT_B_imu: {xyz: [1, 2, 3], qxyzw: [0, 0, 0, 1]}\n";
  SourceOptions o;
  o.radar_frame = "hugin_raf_1";  // absent from /tf_static: the file must be used instead
  o.calibration_file = d / "other.yaml";
  auto src = MeasurementSource::open(d / "dataset.bag", o);
  EXPECT_EQ(src->calibration().T_B_radar.translation(), Vec3(5, 6, 7));
  EXPECT_EQ(src->calibration().T_B_imu.translation(), Vec3(1, 2, 3));
  std::filesystem::remove_all(d);
}

TEST(DatasetWriterErrors, ExtraCalibrationYamlMayNotRedefineTheExtrinsics) {
  const auto d = testing::fresh_dir("errors_extra");
  EXPECT_THROW(DatasetWriter(d, DatasetOptions{}, Calibration{}, "T_B_radar: 1\n"), UsageError);
  EXPECT_THROW(DatasetWriter(d, DatasetOptions{}, Calibration{}, "presets: [unclosed\n"), UsageError);
  DatasetOptions bad;
  bad.profile = "nope";
  EXPECT_THROW(DatasetWriter(d, bad, Calibration{}), UsageError);
  bad.profile = "raydar";
  bad.compression = "zstd";
  EXPECT_THROW(DatasetWriter(d, bad, Calibration{}), UsageError);
  EXPECT_FALSE(std::filesystem::exists(d / "dataset.bag"));
  EXPECT_FALSE(std::filesystem::exists(d / "dataset.bag.partial"));
  std::filesystem::remove_all(d);
}


// Copies of the fixture's bag with every message passed through an edit (python3-rosbag; `topic`,
// `msg`, `t`, `hdr` (the connection header) and `n` (the message index) are in scope), all made by
// one python run: name → path of the edited bag.
const std::map<std::string, std::filesystem::path>& edited_bags(const std::filesystem::path& from) {
  static const std::map<std::string, std::string> edits = {
      {"equal", "if topic == '/ground_truth/odom': msg.header.stamp = t.__class__(1, 0)"},
      {"zeroq", "if topic == '/ground_truth/odom' and n > 5:\n"
                "    q = msg.pose.pose.orientation; q.x = q.y = q.z = q.w = 0.0"},
      {"tfzero", "if topic == '/tf_static':\n"
                 "    for tr in msg.transforms: r = tr.transform.rotation; r.x = r.y = r.z = r.w = 0.0"},
      {"nanimu", "if topic == '/imu/data' and n == 7: msg.angular_velocity.y = float('nan')"},
      {"origin", "if 'raydar_time_origin_sec' in hdr: hdr['raydar_time_origin_sec'] = 'soon'"},
  };
  static const std::map<std::string, std::filesystem::path> bags = [&] {
    const auto dir = testing::fresh_dir("errors_edited_bags");
    std::filesystem::create_directories(dir);
    std::string script = "import sys, rosbag\nsrc = list(rosbag.Bag(sys.argv[1]).read_messages(return_connection_header=True))\n";
    std::map<std::string, std::filesystem::path> out;
    for (const auto& [name, edit] : edits) {
      out[name] = dir / (name + ".bag");
      script += "out = rosbag.Bag('" + out[name].string() + "', 'w')\n"
                "for n, (topic, msg, t, hdr) in enumerate(rosbag.Bag(sys.argv[1]).read_messages(return_connection_header=True)):\n";
      std::istringstream lines(edit);
      for (std::string l; std::getline(lines, l);) script += "    " + l + "\n";
      script += "    out.write(topic, msg, t, connection_header=hdr)\nout.close()\n";
    }
    std::ofstream(dir / "edit.py") << script;
    testing::run_command(testing::system_python() + " " + (dir / "edit.py").string() + " " + from.string());
    return out;
  }();
  return bags;
}

std::string truth_error(const std::filesystem::path& bag) {
  try {
    MeasurementSource::open(bag)->ground_truth();
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST_F(DatasetErrors, BagTruthWithEqualStampsIsAnErrorNotAnEndlessFit) {
  // Used to loop allocating until std::bad_alloc downstream.
  const auto bag = edited_bags(*dir_ / "dataset.bag").at("equal");
  const std::string e = truth_error(bag);
  EXPECT_MENTIONS(e, bag.string());
  EXPECT_MENTIONS(e, "/ground_truth/odom message 2: stamp");
  EXPECT_MENTIONS(e, "does not increase");
}

TEST_F(DatasetErrors, BagTruthWithAZeroQuaternionIsAnError) {
  EXPECT_MENTIONS(truth_error(edited_bags(*dir_ / "dataset.bag").at("zeroq")), "quaternion norm 0 is off by more than 1e-3 from 1");
}

TEST_F(DatasetErrors, TfStaticWithAZeroQuaternionNamesTheTransform) {
  const std::string e = data_error(edited_bags(*dir_ / "dataset.bag").at("tfzero"));
  EXPECT_MENTIONS(e, "/tf_static: transform base_link → ");
  EXPECT_MENTIONS(e, "quaternion norm 0");
}

TEST_F(DatasetErrors, NonFiniteImuInABagNamesTopicAndMessage) {
  const std::string e = data_error(edited_bags(*dir_ / "dataset.bag").at("nanimu"));
  EXPECT_MENTIONS(e, "/imu/data message");
  EXPECT_MENTIONS(e, "is not a finite number");
}

TEST_F(DatasetErrors, NonNumericTimeOriginHeaderNamesTheHeader) {
  // Used to escape as "raydar: error: stoll".
  EXPECT_MENTIONS(data_error(edited_bags(*dir_ / "dataset.bag").at("origin")),
                  "connection header raydar_time_origin_sec 'soon' is not an integer");
}

TEST_F(DatasetErrors, NonFiniteImuRowNamesFileLineAndColumn) {
  const auto d = copy("nanimu");
  replace_line(d / "imu.csv", 5, "0.01,0.01,0.01,0,nan,0,0,0,9.8,nan,nan,nan,nan");
  EXPECT_MENTIONS(data_error(d), (d / "imu.csv").string() + ":5: column 5: 'nan' is not a finite number");
  replace_line(d / "imu.csv", 5, "0.01,0.01,0.01,0,0,0,0,0,inf,nan,nan,nan,nan");
  EXPECT_MENTIONS(data_error(d), ":5: column 9: 'inf' is not a finite number");
  replace_line(d / "imu.csv", 5, "0.01,0.01,0.01,0,0,0,0,0,9.8,0,0,inf,1");
  EXPECT_MENTIONS(data_error(d), ":5: columns 10-13: the AHRS quaternion");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, SpecialFilesAreRefusedByTypeInsteadOfBlocking) {
  // A FIFO in place of a file used to block the reader forever.
  const auto d = copy("fifo");
  std::filesystem::remove(d / "imu.csv");
  ASSERT_EQ(::mkfifo((d / "imu.csv").c_str(), 0600), 0);
  EXPECT_MENTIONS(data_error(d), (d / "imu.csv").string() + ": cannot read: is a FIFO, not a regular file");
  ASSERT_EQ(::mkfifo((d / "x.bag").c_str(), 0600), 0);
  EXPECT_MENTIONS(data_error(d / "x.bag"), "is a FIFO");
  std::filesystem::remove(d / "calibration.yaml");
  std::filesystem::create_directory(d / "calibration.yaml");
  EXPECT_MENTIONS(data_error(d), "calibration.yaml: cannot read calibration: is a directory, not a file");
  EXPECT_MENTIONS(data_error("/dev/zero"), "/dev/zero");
  std::filesystem::remove_all(d);
}
// A truth label (material, object id, flags) stored as a float may hold a value its field cannot:
// the reader names the file, the property's header line and the allowed range instead of
// narrowing it (found by fuzz_ply: a float-to-int overflow).
TEST(PlyScanErrors, ATruthLabelOutsideItsFieldNamesThePropertyAndTheRange) {
  const auto d = testing::fresh_dir("ply_label");
  std::filesystem::create_directories(d);
  const auto file = d / "scan.ply";
  // Two vertices as write_radar_ply lays them out, except object_id's type; the second one's
  // object_id is `object_id`.
  auto write = [&](ply::Type object_id_type, double object_id) {
    ply::Header h;
    ply::Element& v = h.add("vertex", 2);
    for (const char* p : {"x", "y", "z", "doppler", "snr_db", "power", "range", "azimuth", "elevation", "truth_range",
                          "truth_doppler", "truth_vx", "truth_vy", "truth_vz"})
      v.add(p, ply::Type::f32);
    v.add("material", ply::Type::u16);
    v.add("object_id", object_id_type);
    v.add("flags", ply::Type::u8);
    std::vector<std::uint8_t> body(2 * v.stride);
    std::uint8_t* dst = body.data();
    for (double id : {7.0, object_id}) {
      for (int i = 0; i < 14; ++i) ply::put(dst, 1.0f);
      ply::put(dst, std::uint16_t{3});
      if (object_id_type == ply::Type::f64) ply::put(dst, id);
      else ply::put(dst, static_cast<std::int32_t>(id));
      ply::put(dst, std::uint8_t{0});
    }
    ply::write_file(file, h, {body});
  };
  auto error_of = [&] {
    RadarScan scan;
    try {
      read_radar_ply(file, scan);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    EXPECT_EQ(scan.truth.size(), 2u);
    return std::string();
  };
  write(ply::Type::f64, 1e20);
  const std::string too_big = error_of();
  EXPECT_MENTIONS(too_big, file.string() + ":19: vertex 1: 'object_id' is 1e+20");
  EXPECT_MENTIONS(too_big, "whole number from 0 to 4294967295");
  write(ply::Type::f64, 2.5);
  EXPECT_MENTIONS(error_of(), "'object_id' is 2.5");
  write(ply::Type::i32, -1);
  EXPECT_MENTIONS(error_of(), "'object_id' is -1");
  write(ply::Type::f64, 4294967295.0);
  EXPECT_EQ(error_of(), "");
  std::filesystem::remove_all(d);
}
}  // namespace
}  // namespace raydar
