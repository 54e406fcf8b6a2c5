#pragma once
// One radar scan as a binary little-endian PLY file (Open3D, numpy, CloudCompare read it).
//
// Vertex properties, in this order: float x y z doppler snr_db power range azimuth elevation (the
// RadarPoint fields, radar frame R), then — when the scan carries its truth side channel — float
// truth_range truth_doppler truth_vx truth_vy truth_vz, ushort material, uint object_id, uchar flags.
// Header comments carry the scan's seq and its three times (`comment t_meas 12.062500000`).
#include <filesystem>

#include "sim/measurements.hpp"

namespace raydar {

// Writes `scan` (points, and truth if scan.truth is non-empty; then it must have one entry per
// point). DataError if the file cannot be written.
void write_radar_ply(const std::filesystem::path& path, const RadarScan& scan);

// Reads a scan written by write_radar_ply (or any binary little-endian PLY whose vertices have at
// least the nine RadarPoint properties, of any scalar type). Fills scan.points; scan.truth when
// `read_truth` and the file has every truth property (else it is cleared); seq and times when the
// header comments carry them. DataError naming the file on anything malformed.
void read_radar_ply(const std::filesystem::path& path, RadarScan& scan, bool read_truth = true);

}  // namespace raydar
