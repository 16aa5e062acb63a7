/// @file
/// gapstiff: the small-strain shear stiffness of gap-graded granular soils after Shi, Nie, Zhao &
/// Gao, "A homogenization equation for the small strain stiffness of gap-graded granular
/// materials". Umbrella header of the core (Eigen only: no Ceres, no DEM).
#pragma once

#define GAPSTIFF_VERSION_MAJOR 0
#define GAPSTIFF_VERSION_MINOR 1
#define GAPSTIFF_VERSION_PATCH 0

#include "gapstiff/diagnostic.hpp"
#include "gapstiff/elasticity.hpp"
#include "gapstiff/hardin.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/mixture_laws.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"
#include "gapstiff/presets.hpp"
#include "gapstiff/structure.hpp"
#include "gapstiff/units.hpp"
#include "gapstiff/void_ratio_functions.hpp"
