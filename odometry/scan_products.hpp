#pragma once
// What the built-in methods derive from one radar scan alone, made once per scan and shared.
//
// Several methods compute the same thing from the same scan: the five scan matchers each run the
// imu_doppler method's dead reckoning as their prior (the same ego-velocity fit with the same random
// stream), `apdgicp` and `apdgicp_imu_prior` build the same preprocessed cloud, k-d tree and
// covariances in the radar frame, `ndt` the same preprocessed cloud, `icp` and `icp_4dof` theirs.
// Each is a pure function of the scan and a key (the configuration, and the random stream where it
// draws), so whichever method asks first makes it and the others with an equal key get the same
// object: the outputs are those of every method computing its own, bit for bit.
//
// The suite (app/suite.cpp) makes one ScanProducts per scan it feeds and hands it to each built-in
// method with that scan (OdometryMethod::share_products). A method used on its own (tests,
// raydar_bench, a user's program) has none and makes everything itself. A ScanProducts answers only
// for the scan object it was made for (`of`), so a method handed another scan makes its own.
//
// Threads: the methods run in parallel. The first caller of a key makes the value inside
// tbb::collaborative_call_once, so callers of the same key that arrive meanwhile help with the
// value's own parallel loops instead of blocking, and the maker does not pick up other tasks
// (no method can wait on itself).
#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <tbb/collaborative_call_once.h>

#include "sim/measurements.hpp"

namespace raydar {

class ScanProducts {
 public:
  explicit ScanProducts(const RadarScan& scan) : scan_(&scan) {}
  ScanProducts(const ScanProducts&) = delete;
  ScanProducts& operator=(const ScanProducts&) = delete;

  // Whether these are the products of this very scan object.
  bool of(const RadarScan& scan) const { return &scan == scan_; }
  // How many distinct products were asked for.
  std::size_t size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
  }

  // The T that make() returns, made by the first caller whose key compares equal (same T, same Key
  // type, ==) and shared with the later ones. An exception from make() reaches its caller and
  // leaves the key unmade.
  template <class T, class Key, class Make>
  std::shared_ptr<const T> get(const Key& key, Make&& make) {
    Entry<T, Key>& e = entry<T>(key);
    tbb::collaborative_call_once(e.once, [&] { e.value = std::make_shared<const T>(make()); });
    return e.value;
  }

 private:
  struct EntryBase {
    virtual ~EntryBase() = default;
  };
  template <class T, class Key>
  struct Entry : EntryBase {
    explicit Entry(const Key& k) : key(k) {}
    Key key;
    tbb::collaborative_once_flag once;
    std::shared_ptr<const T> value;
  };
  template <class T, class Key>
  Entry<T, Key>& entry(const Key& key) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& e : entries_)
      if (auto* t = dynamic_cast<Entry<T, Key>*>(e.get()); t && t->key == key) return *t;
    entries_.push_back(std::make_unique<Entry<T, Key>>(key));
    return static_cast<Entry<T, Key>&>(*entries_.back());
  }

  const RadarScan* scan_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<EntryBase>> entries_;  // a handful per scan: a linear search
};

// make() through `products` when they are this scan's, else made here and not shared.
template <class T, class Key, class Make>
std::shared_ptr<const T> shared_product(ScanProducts* products, const RadarScan& scan, const Key& key, Make&& make) {
  if (products && products->of(scan)) return products->get<T>(key, std::forward<Make>(make));
  return std::make_shared<const T>(make());
}

}  // namespace raydar
