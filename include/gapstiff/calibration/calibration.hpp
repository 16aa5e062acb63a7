/// @file
/// Umbrella header of the calibration component (needs Ceres): the dataset and its reader, the
/// parameter vector, the closed-form start, the fits with uncertainties (options, residual,
/// identifiability, stages, estimates, results), the fits of a file's groups, the model
/// comparison, reports, plots and synthetic data.
#pragma once

#include "gapstiff/calibration/compare.hpp"
#include "gapstiff/calibration/compare_report.hpp"
#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/estimates.hpp"
#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/group_plot.hpp"
#include "gapstiff/calibration/group_report.hpp"
#include "gapstiff/calibration/groups.hpp"
#include "gapstiff/calibration/identifiability.hpp"
#include "gapstiff/calibration/least_squares.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/calibration/report.hpp"
#include "gapstiff/calibration/residual.hpp"
#include "gapstiff/calibration/residual_statistics.hpp"
#include "gapstiff/calibration/stage.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/calibration/synthetic.hpp"
