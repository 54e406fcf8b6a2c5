#pragma once
// The odometry suite as the pipeline and `raydar odometry` run it: the selected methods fed the
// same measurement stream (in parallel over methods), then scored against exact truth.
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "odometry/method.hpp"
#include "odometry/methods.hpp"
#include "recording/measurement_stream.hpp"
#include "sim/config.hpp"
#include "sim/trajectory.hpp"

namespace raydar {

// How far outside the truth's time span an estimate may lie and still be scored (against the
// truth's end pose): two samples of a 100 Hz truth.tum, which may end just before the last estimate.
constexpr double kTruthSpanTolerance_s = 0.02;

// A method a program built on the installed package brings (docs/YOUR_METHOD.md §2): it runs after
// the scenario's `methods:` on the same stream and is timed and scored like them, except that its
// scans come without RadarScan::truth (it cannot read what it is scored against). `make` builds it
// from the scenario's seed; its parameters are the program's own business.
struct UserMethod {
  std::string id;  // estimates/<id>.tum and metrics.json's key: [A-Za-z0-9_-], not a built-in id
  std::function<std::unique_ptr<OdometryMethod>(std::uint64_t seed)> make;
};

class OdometrySuite {
 public:
  // Builds every method (so each one's `odometry.<id>` parameters are parsed and checked) and
  // keeps the `selected` ones, then the `user` ones (UsageError for a bad or repeated id).
  OdometrySuite(const std::vector<std::string>& selected, const ConfigNode& odometry_section, std::uint64_t seed,
                const std::vector<UserMethod>& user = {});

  void set_calibration(const Calibration& calib);
  // An external method's result (app/external_run.hpp), scored like a built-in after the built-ins,
  // in the order added. `scans`: the scans of the stream it read (its runtime per scan); a result
  // whose status is not "ok" has metrics.json "status" and "error" and no metrics.
  void add_external(const std::string& id, std::vector<OdometryEstimate> estimates, double wall_s, std::size_t scans,
                    const std::string& status, const std::string& error);
  // Feeds events (in arrival order) to every method, methods in parallel (TBB).
  void feed(const std::vector<MeasurementEvent>& events);

  std::size_t size() const { return runs_.size(); }
  const std::string& id(std::size_t i) const { return runs_[i].id; }
  const std::vector<OdometryEstimate>& estimates(std::size_t i) const { return runs_[i].estimates; }

  // Writes estimates/<id>.tum into `dir`.
  void write_estimates(const std::filesystem::path& dir) const;
  // metrics.json's "methods" object: per method final drift, APE, RPE 1 m / 10 m, KITTI, NEES,
  // runtime, diverged (docs/RUN.md states the divergence rule). With no truth, metrics are null.
  // Only the estimates within kTruthSpanTolerance_s of the truth's span are scored (a method
  // with others says how many in "estimates_outside_truth"); none of them at all is a DataError
  // naming `truth_name` and both time spans.
  nlohmann::ordered_json evaluate(const Trajectory* truth, const std::string& truth_name = "truth") const;
  // Wall seconds each method spent, by id.
  nlohmann::ordered_json busy_seconds() const;

 private:
  struct Run {
    std::string id;
    std::unique_ptr<OdometryMethod> method;
    std::vector<OdometryEstimate> estimates;
    double busy_s = 0.0;
    std::size_t scans = 0;
    bool user = false;      // a UserMethod: gets its scans without the truth side channel
    bool external = false;  // method is null; status and error say how its command went
    std::string status, error;
  };
  nlohmann::ordered_json evaluate_one(const Run& m, const Trajectory* truth) const;
  std::vector<Run> runs_;
};

// The one stream loop, for a simulation and a replay alike: pulls every event of `source` in
// arrival order, feeds the suite each scan together with the IMU samples that arrived before it
// (methods in parallel over that batch; a stream without scans in batches of 1024 samples), and hands
// each event to `observe` in the same order: one call at a time, each batch's on one task while the
// next batch is read and fed (so `observe` must not touch the suite or the source). Returns once every
// event is observed; an exception from `observe` comes out of this call. Holds at most two scans.
// Returns the scans fed.
std::size_t stream_to_suite(MeasurementSource& source, OdometrySuite& suite,
                            const std::function<void(const MeasurementEvent&)>& observe = {});

// Distance travelled along the truth from its start to each of the given (sorted) times.
std::vector<double> truth_distance_at(const Trajectory& truth, const std::vector<double>& times);

}  // namespace raydar
