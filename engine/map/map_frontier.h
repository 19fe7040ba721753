// The frontiers of a map, read from its rows (map.csv read back, so a resumed map gives the same):
// along each line of the grid (the x axis at every y; for a 2-D map also the y axis at every x).
//   empirical   the longest run of consecutive convergent points (every case of the assumed set
//               converged, map_case.h), its lower and upper edge: the last convergent value and
//               the next grid value (the frontier lies between them: the grid spacing is its
//               uncertainty), or "censored" where the run reaches the grid's end. With M cases all
//               convergent, a case of the assumed set fails there with probability below
//               1 - 0.05^(1/M) (95 %, one-sided: the cases are the only other uncertainty).
//   certified   the same run for the points the theorem certifies (grid), and analytic values:
//               ε* (for an ε axis: the theorem's frontier; A5's largest admissible ε <= ε* too)
//               and where max_i δ_i D_iM = 1/e (Φ1's delay condition; linear interpolation
//               between the two grid points around it, exact where the product is linear in
//               the key, as for delays and gains).
//   ratios      empirical upper edge / ε*, and / the delay-condition value: how conservative.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "map/map_csv.h"
#include "map/map_grid.h"

namespace esv::map {

// One line of the grid: rows ordered along it, their axis values.
nlohmann::json line_frontier(const std::vector<const CsvRow*>& line,
                             const std::vector<double>& values, const MapAxis& axis,
                             std::int64_t cases);

// Every line: {"x": [per y], "y": [per x] (2-D only)}.
nlohmann::json map_frontiers(const MapCsvFile& file, const MapGrid& grid, std::int64_t cases);

// Upper bound (95 %, one-sided) of a failure probability when none of m cases failed.
double zero_failure_bound(std::int64_t m);

}  // namespace esv::map
