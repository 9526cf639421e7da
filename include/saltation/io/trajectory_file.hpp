#pragma once
// The trajectory file of `saltation trajectory`: HDF5 (layout in docs/file_format.md) or CSV.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "saltation/config/scene.hpp"
#include "saltation/ensemble/ensemble.hpp"
#include "saltation/io/file_format.hpp"
#include "saltation/io/h5file.hpp"

namespace saltation {

// A traced grain: /trajectory/{t,x,y,u,v,hop,step_end} and its hops.
void write_trajectory(H5Writer& file, const Trajectory& trajectory, const Scene& scene);
// The same layout written while the grain is traced: the points go to the file `chunk` at a time, so at
// most one chunk of them is ever in memory (the file's datasets are chunked and extendible).
class TrajectoryFileWriter {
 public:
  TrajectoryFileWriter(H5Writer& file, const Scene& scene, std::size_t chunk = 65536);
  void add(const TrajectoryPoint& point);  // buffered; the buffer goes to the file when it holds a chunk
  void finish(const std::vector<Hop>& hops);  // the last points, the metadata and the hops
  std::uint64_t written() const { return written_; }
  std::size_t max_buffered() const { return max_buffered_; }

 private:
  void flush();
  H5Writer& file_;
  const Scene& scene_;
  std::size_t chunk_;
  std::vector<double> t_, x_, y_, u_, v_;
  std::vector<std::uint64_t> hop_, step_end_;
  std::uint64_t written_ = 0;
  std::size_t max_buffered_ = 0;
};
// Columns t,x,y,u,v,hop,kind in SI units; kind is "step" (a solver step) or "dense" (a dense-output sample).
void write_trajectory_csv(std::ostream& out, const Trajectory& trajectory);
void write_trajectory_csv_header(std::ostream& out);
void write_trajectory_csv_row(std::ostream& out, const TrajectoryPoint& point);
// Writes FILE.h5 or FILE.csv (by extension; anything else is an InputError), leaving no partial file on failure.
void save_trajectory(const std::string& path, const Trajectory& trajectory, const Scene& scene);
// As save_trajectory, with the points streamed from `trace` (trace_grain with a sink) as it runs; returns
// its hops.
using TraceFunction = std::function<std::vector<Hop>(const TrajectorySink&)>;
std::vector<Hop> stream_trajectory(const std::string& path, const Scene& scene, const TraceFunction& trace);

}  // namespace saltation
