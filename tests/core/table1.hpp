// The paper's Table 1 (Shi et al.): the DEM specimens' coarse mass fraction psi_a (%), overall
// void ratio e at each stress level, coarse volume fraction phi_a (%), and particle counts.
// Both phases have the same particle density (2650 kg/m^3), so Eq. (2)+(3) reduce to
// phi_a = psi_a / (1 + e).
#pragma once
#include <vector>

struct Table1Row {
  const char* series;
  double psi_percent;
  std::vector<double> e;  // at 50, 100, 200 kPa (Series 3: at 100 kPa only)
  double phi_percent;
  int n_fines;
  int n_aggregates;
};

inline const std::vector<Table1Row>& table1_mixtures() {
  static const std::vector<Table1Row> rows{
      {"Series-1", 8.1, {0.588, 0.587, 0.584}, 5.1, 18954, 26},
      {"Series-1", 15.4, {0.564, 0.563, 0.561}, 9.8, 17948, 51},
      {"Series-1", 28.9, {0.518, 0.517, 0.515}, 19.0, 15929, 101},
      {"Series-1", 52.3, {0.443, 0.442, 0.440}, 36.3, 11781, 202},
      {"Series-2", 8.1, {0.633, 0.631, 0.630}, 4.9, 18968, 26},
      {"Series-2", 15.6, {0.608, 0.607, 0.605}, 9.7, 17959, 52},
      {"Series-2", 29.5, {0.564, 0.562, 0.561}, 18.9, 15893, 104},
      {"Series-2", 53.1, {0.479, 0.478, 0.477}, 35.9, 11713, 207},
      {"Series-3", 8.1, {0.589}, 5.1, 18954, 26},
      {"Series-3", 15.4, {0.566}, 9.8, 17954, 51},
      {"Series-3", 28.8, {0.527}, 18.9, 15942, 101},
      {"Series-3", 41.2, {0.493}, 27.6, 13912, 152},
      {"Series-3", 51.9, {0.460}, 35.5, 12005, 202},
  };
  return rows;
}
