#pragma once
// Output formats of runs: the ensemble and trajectory files and the reports (one header each).
#include "saltation/io/ensemble_file.hpp"
#include "saltation/io/report.hpp"
#include "saltation/io/trajectory_file.hpp"
