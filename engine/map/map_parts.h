// The folder of a distributed map (`mpirun -np N esv map ...`, cli/mpi_map.cpp): DIR/rank-<k>/
// holds the map.csv rows rank k streamed (run_map with MapOptions::only_points), DIR/map.csv and
// DIR/map.json the merge of every part, in the same layout as a single-process map (so `esv
// report`, a plain `--resume` and make_maps.py read it unchanged). Nothing here uses MPI.
#pragma once

#include <cstdint>
#include <set>
#include <string>

#include "map/map_csv.h"

namespace esv::map {

// Before any point runs (root only). Without resume/force, an existing DIR/map.csv or
// DIR/rank-*/map.csv is refused; with force they (and map.json) are removed; resume touches
// nothing.
void prepare_map_parts_folder(const std::string& dir, bool resume, bool force);

// The points with a row in DIR/map.csv or any DIR/rank-*/map.csv; a part written for another map
// (identity) is refused with InputError naming it.
std::set<std::int64_t> map_points_done(const std::string& dir, const std::string& identity, int n);

// Every part's rows and DIR/map.csv's, one per point, written to DIR/map.csv in point order
// (atomically) and returned as read back.
MapCsvFile merge_map_parts(const std::string& dir, const std::string& identity, int n);

}  // namespace esv::map
