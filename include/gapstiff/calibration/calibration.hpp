/// @file
/// Umbrella header of the calibration component (needs Ceres): dataset + CSV reader, closed-form
/// start, fits with uncertainties, reports, plots and synthetic data.
#pragma once

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/calibration/report.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/calibration/synthetic.hpp"
