#pragma once
// Procedural university car park: flat asphalt with curbs, building facades (concrete piers and
// spandrels with recessed glass) on three sides, rows of parked cars, lamp posts, a few trees and
// walking pedestrians (moving actors). The route is a rounded rectangle in the aisles that a
// hand-pushed trolley follows. See docs/WORLDS.md.
#include <cstdint>

#include "worlds/world.hpp"

namespace raydar {

struct CarparkParams {
  double rect_length_m = 60.0, rect_width_m = 30.0;  // the route rectangle (aisle centre lines)
  int laps = 2;
  double corner_radius_m = 3.0;
  double aisle_width_m = 7.0;
  double cruise_speed_mps = 1.0;    // a pushed trolley
  double start_standstill_s = 5.0;
  double route_spacing_m = 0.5;
  double occupancy = 0.7;           // share of parking bays with a car
  double building_height_min_m = 10.0, building_height_max_m = 20.0;
  int pedestrians = 4;
  double lamp_spacing_m = 20.0;
  int trees = 5;

  // One lap.
  static CarparkParams short_variant();
};

World make_carpark(const CarparkParams& p, std::uint64_t seed);

}  // namespace raydar
