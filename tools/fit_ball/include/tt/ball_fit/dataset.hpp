// Recorded ball flights (CSV t,x,y,z per sample) and the MPI-IS tennicam
// data set (../shared/data/mpi_ball_trajectories, see its README): loading,
// spin class from the file name, the fixed fit/held-out split and the frame
// change from the lab's frame to ours.
#pragma once

#include <string>
#include <vector>

#include "tt/ball/state.hpp"

namespace tt::ball_fit {

using ball::Vec3;

struct Flight {
  std::string source;      ///< file name
  std::string spin_class;  ///< "backspin", "topspin" or "no_spin"
  int index = 0;           ///< trajectory index within the file
  std::vector<double> t;   ///< s, from the flight's first sample
  std::vector<Vec3> p;     ///< m, in the recording's frame
  [[nodiscard]] std::size_t size() const { return t.size(); }
  /// Sample with the lowest z: the bounce (or the last sample before it).
  [[nodiscard]] std::size_t lowestSample() const;
};

/// Reads a CSV with a header naming at least `t,x,y,z` (optional
/// `trajectory` column splitting it into flights). Throws std::runtime_error
/// naming file and line on malformed rows.
std::vector<Flight> loadFlightsCsv(const std::string& path, const std::string& spin_class);

/// All four files of the MPI folder, in a fixed order.
std::vector<Flight> loadMpiDataset(const std::string& folder);

/// The fixed split: flights with an odd index within their file are held out
/// for evaluation, even ones are fitted.
[[nodiscard]] bool isHeldOut(const Flight& f);

/// Lab frame to world: the lab's table surface is at z = table_z and its x
/// axis runs along ours; x_offset puts the lab's bounces on our table.
struct LabFrame {
  double x_offset = 1.40;
  double table_z = 0.74;
  [[nodiscard]] Vec3 toWorld(const Vec3& lab) const {
    return {lab.x() - x_offset, lab.y(), lab.z() - table_z};
  }
  [[nodiscard]] Vec3 toLab(const Vec3& w) const {
    return {w.x() + x_offset, w.y(), w.z() + table_z};
  }
};

}  // namespace tt::ball_fit
